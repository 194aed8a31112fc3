#!/usr/bin/env bash
# Mutation testing with cargo-mutants (`cargo install cargo-mutants`), in
# bounded slices: one source file per run, a per-mutant test timeout, one job
# (--in-place tests one mutant at a time),
# at low priority, in the dev profile (target/debug: a release rebuild of the
# host costs ~55 s per mutant on 2 cores, a dev one a fraction of it). Slices
# run across sessions; each slice's results go to docs/mutants/SLICE/mutants.out
# (caught.txt, missed.txt, unviable.txt, timeout.txt, outcomes.json) and the
# README's mutation table is read from there.
#
#   scripts/mutants.sh SLICE [BUDGET_SECONDS]
#
# SLICE: form | lp1_check | verify | force | force_check | cone | force_verdict
#   | exact | nguyen | contact_forces
#   | controller_program | controller_rest (parts of contact_forces) | validate
#   | simplex_resolve (the simplex's refinement and re-solve)
#   | simplex_ratio (pricing, the ratio test and the long Phase I step)
#   | linalg_lanes (the SVD, the Householder complements, Mat's products)
#   | front_door_share (the analysis on the solver's buffers)
#   | simplex_store (the certification's stored rows) | list
# BUDGET_SECONDS (default 3600): the whole slice is stopped (SIGINT, so
# cargo-mutants restores the source) when it runs over; the mutants not
# reached are then simply absent from the slice's outcomes.
#
# MUTANTS_RE=REGEX mutates only the functions whose names match (cargo-mutants
# --re), e.g. the functions a change touched.
#
# MUTANTS_ITERATE=1 continues a slice: the mutants already caught or
# unviable in its output directory are skipped (cargo-mutants --iterate).
#
# The mutants are tested in place (--in-place: the worktree's own build is
# reused instead of a fresh copy): do not edit the tree while a slice runs;
# the script checks that the source is restored afterwards.
set -euo pipefail
cd "$(dirname "$0")/.."

slice="${1:-}"
budget="${2:-3600}"
case "$slice" in
  form) file=kernel/src/closure/form.rs ;;
  lp1_check) file=kernel/src/closure/lp1_check.rs ;;
  verify) file=kernel/src/lp/verify.rs ;;
  force) file=kernel/src/closure/force.rs ;;
  force_check) file=kernel/src/closure/force_check.rs ;;
  cone) file=kernel/src/closure/cone.rs ;;
  force_verdict) file=kernel/src/closure/force_verdict.rs ;;
  exact) file=kernel/src/closure/exact.rs ;;
  nguyen) file=kernel/src/closure/nguyen.rs ;;
  contact_forces) file="kernel/src/controller/*.rs" ;;
  controller_program) file=kernel/src/controller/program.rs ;;
  controller_rest) file="kernel/src/controller/{kept,request}.rs" ;;
  validate) file=host/src/validate.rs ;;
  simplex_resolve) file="kernel/src/lp/simplex/{certify,resolve}.rs" ;;
  simplex_ratio) file="kernel/src/lp/simplex/{ratio,ratio_rows}.rs" ;;
  linalg_lanes) file="kernel/src/linalg/{mat,householder,svd}.rs" ;;
  front_door_share) file="kernel/src/{analysis.rs,controller/buffers.rs}" ;;
  simplex_store) file="kernel/src/lp/simplex/{rows,certify,problem,scaling}.rs" ;;
  list)
    for f in kernel/src/closure/{form,lp1_check,force,force_check,force_verdict,cone,exact,nguyen}.rs kernel/src/lp/verify.rs "kernel/src/controller/*.rs" host/src/validate.rs; do
      echo "$f: $(cargo mutants --list --file "$f" | wc -l) mutants"
    done
    exit 0
    ;;
  *)
    echo "usage: scripts/mutants.sh form|lp1_check|verify|force|force_check|cone|force_verdict|exact|nguyen|contact_forces|controller_program|controller_rest|validate|simplex_resolve|simplex_ratio|linalg_lanes|front_door_share|simplex_store|list [BUDGET_SECONDS]" >&2
    exit 2
    ;;
esac

# The test binaries that exercise each file (a narrower set keeps a
# mutant's rebuild short; a mutant missed here could still be caught by
# another binary, so "missed" is conservative).
case "$slice" in
  form) tests=(--lib --test form_closure --test thresholds --test lp_capacity --test lp1_check --test f32_front_door) ;;
  lp1_check) tests=(--lib --test lp1_check --test form_closure) ;;
  verify) tests=(--lib --test lp1_check --test force_closure --test lp2_oracle) ;;
  force) tests=(--lib --test force_closure --test lp2_oracle --test sf_cone --test thresholds --test force_check --test lp_capacity --test f32_front_door) ;;
  force_check) tests=(--test force_check --test force_closure) ;;
  cone) tests=(--lib --test cone --test sf_cone --test lp2_oracle --test force_closure --test front_door) ;;
  force_verdict) tests=(--lib --test force_closure --test thresholds --test f32_front_door) ;;
  exact) tests=(--lib --test exact_closure --test f32_front_door) ;;
  nguyen) tests=(--lib --test form_closure --test f32_quality) ;;
  contact_forces | controller_program | controller_rest | front_door_share) tests=(--lib --test force_closure --test thresholds --test front_door --test grip) ;;
  validate) tests=(--lib --test validate_checks --test cli) ;;
  simplex_resolve) tests=(--lib --test resolve --test grip --test simplex) ;;
  simplex_ratio) tests=(--lib --test simplex --test grip --test f32_lp) ;;
  linalg_lanes) tests=(--lib --test svd --test subspace --test f32_linalg --test quality) ;;
  simplex_store) tests=(--lib --test simplex --test lp_capacity --test lp2_oracle --test resolve --test grip) ;;
esac

out="docs/mutants/$slice"
mkdir -p "$out"
iterate=()
[ "${MUTANTS_ITERATE:-0}" = 1 ] && iterate=(--iterate)
[ -n "${MUTANTS_RE:-}" ] && iterate+=(--re "$MUTANTS_RE")
status=0
timeout --signal=INT --kill-after=120 "$budget" \
  nice -n 15 cargo mutants --in-place --baseline skip \
    --file "$file" --timeout 120 --build-timeout 600 "${iterate[@]}" \
    --output "$out" -- "${tests[@]}" || status=$?
# cargo-mutants exits 2 when mutants were missed, 3 on timeouts; 124 is the
# budget running out.
echo "slice $slice: cargo-mutants exit $status; results in $out/mutants.out"
git diff --quiet -- kernel/src host/src || {
  echo "the source tree is modified after the run: restore it (git checkout)" >&2
  exit 1
}
