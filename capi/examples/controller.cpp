// A hand controller's contact-force loop in C++17, as kernel/examples/controller.rs
// writes it in Rust: the solver lives in static storage (no heap), the grasp
// is loaded once, then 1,000 cycles resist the object's weight while the
// gravity direction swings 30 degrees either side of -y in the x-y plane.
// Prints the cycles resisted, the last lambda and tau, and the median and
// worst cycle time.
//
// Example 1 of the chapter: contacts at (-0.8, -0.6, 0) (SF) and (0.8, -0.6, 0)
// (HF) on the unit sphere, mu = 1, torsion 0.5; joints 1-2 move contact 1,
// joints 3-5 move contact 2 (the same grasp as the Rust example).
//
// Build: scripts/capi.sh (C++17, -Wall -Wextra -Werror -pedantic, sanitizers).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "grasp_kernel.h"

namespace {

// Static storage sized by the header's constants (Small preset).
alignas(GK_GRASP_ALIGN) unsigned char grasp_mem[GK_GRASP_SMALL_SIZE];
alignas(GK_SOLVER_ALIGN) unsigned char solver_mem[GK_SOLVER_SMALL_SIZE];

constexpr int kCycles = 1000;
constexpr double kMass = 0.1;
constexpr double kGravity = 9.81;
constexpr double kPi = 3.14159265358979323846;

bool ok(gk_status s, const gk_error_detail &d, const char *what) {
    if (s != GK_OK) {
        std::fprintf(stderr, "%s: %s (contact %u, joint %u)\n", what, gk_status_str(s), d.contact,
                     d.joint);
    }
    return s == GK_OK;
}

bool build(gk_grasp *g, gk_error_detail &d) {
    const std::array<gk_contact, 2> contacts{{
        {{-0.8, -0.6, 0.0}, {0.8, 0.6, 0.0}, {-0.6, 0.8, 0.0}, 1, GK_MODEL_SF, 1.0, 0.5},
        {{0.8, -0.6, 0.0}, {-0.8, 0.6, 0.0}, {-0.6, -0.8, 0.0}, 1, GK_MODEL_HF, 1.0, 0.5},
    }};
    const std::array<gk_joint, 5> joints{{
        {GK_JOINT_REVOLUTE, 0, {-0.6, -1.7, 0.0}, {0.0, 0.0, 1.0}, 1u},
        {GK_JOINT_REVOLUTE, 0, {0.1, -1.8, 0.0}, {0.0, 0.0, 1.0}, 1u},
        {GK_JOINT_REVOLUTE, 0, {1.3, -1.6, 0.0}, {0.6, 0.8, 0.0}, 2u},
        {GK_JOINT_REVOLUTE, 0, {1.3, -1.6, 0.0}, {0.98994949, 0.14142136, 0.0}, 2u},
        {GK_JOINT_REVOLUTE, 0, {1.44, -1.08, 0.0}, {0.0, 0.0, 1.0}, 2u},
    }};
    for (const auto &c : contacts) {
        if (!ok(gk_grasp_add_contact(g, &c, &d), d, "gk_grasp_add_contact")) return false;
    }
    for (const auto &j : joints) {
        if (!ok(gk_grasp_add_joint(g, &j, &d), d, "gk_grasp_add_joint")) return false;
    }
    return true;
}

}  // namespace

int main() {
    gk_error_detail d{};
    gk_grasp *grasp = nullptr;
    gk_solver *solver = nullptr;
    if (!ok(gk_grasp_init(grasp_mem, sizeof grasp_mem, GK_PRESET_SMALL, GK_SPACE_SPATIAL, &grasp, &d), d,
            "gk_grasp_init") ||
        !ok(gk_solver_init(solver_mem, sizeof solver_mem, GK_PRESET_SMALL, &solver, &d), d,
            "gk_solver_init") ||
        !build(grasp, d) || !ok(gk_solver_load(solver, grasp, &d), d, "gk_solver_load")) {
        return 1;
    }
    std::array<double, 6> g{};
    std::array<double, 7> lambda{};
    std::array<double, 5> tau{};
    const double w = kMass * kGravity;
    gk_resist_request req{g.data(), g.size(), 4.0 * w, lambda.data(), lambda.size(), tau.data(),
                          tau.size()};
    gk_forces f{};
    // One untimed cycle first: it touches the static storage's pages.
    g = {0.0, -w, 0.0, 0.0, 0.0, 0.0};
    if (!ok(gk_solver_resist(solver, &req, &f, &d), d, "gk_solver_resist")) return 1;

    static std::array<double, kCycles> times_us;
    int resisted = 0;
    for (int k = 0; k < kCycles; k++) {
        const double phase = 2.0 * kPi * k / kCycles;
        const double angle = 30.0 * kPi / 180.0 * std::sin(phase);
        const auto t0 = std::chrono::steady_clock::now();
        g = {w * std::sin(angle), -w * std::cos(angle), 0.0, 0.0, 0.0, 0.0};
        const gk_status s = gk_solver_resist(solver, &req, &f, &d);
        const auto t1 = std::chrono::steady_clock::now();
        if (!ok(s, d, "gk_solver_resist")) return 1;
        times_us[static_cast<size_t>(k)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
        resisted += f.resist == GK_RESISTED ? 1 : 0;
    }
    std::sort(times_us.begin(), times_us.end());
    std::printf("Example 1, %d cycles, gravity swinging +-30 degrees (C++ through the C API):\n",
                kCycles);
    std::printf("  resisted %d of %d\n", resisted, kCycles);
    std::printf("  last cycle: lambda = [");
    for (size_t i = 0; i < f.l; i++) std::printf(i ? ", %.4f" : "%.4f", lambda[i]);
    std::printf("]\n              tau = J^T lambda = [");
    for (size_t i = 0; i < f.n_q; i++) std::printf(i ? ", %.4f" : "%.4f", tau[i]);
    std::printf("]\n  margin %.6g\n", f.margin);
    std::printf("  cycle time: median %.2f us, worst %.2f us\n", times_us[kCycles / 2],
                times_us[kCycles - 1]);
    return resisted == kCycles ? 0 : 1;
}
