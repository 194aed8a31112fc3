#!/usr/bin/env bash
# The five plausible bugs of the test audit, planted one at a time in a
# clone of the committed HEAD, each followed by the README's test command
# (`cargo test --workspace --release`). Every one must make it fail; the
# script prints the first failing test binary and tests of each and exits 1
# when a planted bug leaves the suite green (or when a bug's source line is
# gone, so the script must be updated with the code).
#
#   scripts/planted-bugs.sh [CLONE_DIR]
#
# CLONE_DIR (default: a fresh temporary directory) receives the clone; its
# build goes to $CARGO_TARGET_DIR when set (reuse one between runs: each bug
# then rebuilds only the crates it touches). Five release test runs: about
# 20-40 minutes on two cores, so not part of .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-$(mktemp -d)}"
rm -rf "$dir"
git clone -q . "$dir"
python3 - "$dir" <<'PY'
import os, re, subprocess, sys

root = sys.argv[1]
# (name, [(file, original text, planted text)]): each original text must
# occur in the file; every occurrence is replaced.
BUGS = [
    ("LP1 verdict `> 0.0` instead of `> closed_tol`",
     [("kernel/src/closure/form.rs",
       "out.closed = r.objective > settings.closed_tol;",
       "out.closed = r.objective > 0.0;")]),
    ("LP1 and LP2 thresholds both 0",
     [("kernel/src/closure/form.rs",
       "out.closed = r.objective > settings.closed_tol;",
       "out.closed = r.objective > 0.0;"),
      ("kernel/src/closure/force_verdict.rs",
       "Some(d) if d <= closed_tol =>",
       "Some(d) if d <= 0.0 =>")]),
    ("SF cone ignoring the characteristic length (`bt = torsion`)",
     [("kernel/src/closure/cone.rs",
       "let bt = cone.b::<R>() * torsion;",
       "let bt = torsion;")]),
    ("SF cone with `torsion / b` instead of `b torsion`",
     [("kernel/src/closure/cone.rs",
       "let bt = cone.b::<R>() * torsion;",
       "let bt = torsion / cone.b::<R>();")]),
    ("validate's basis, verdict and form_closure_d comparisons disabled",
     [("host/src/validate.rs", "p == computed);", "true);"),
      ("host/src/validate.rs", "                    d <= bound,\n", "                    true,\n"),
      ("host/src/validate.rs", "(d - e).abs() <= 1e-9)", "true)")]),
]

missed = 0
for name, edits in BUGS:
    saved = {}
    for path, old, new in edits:
        p = os.path.join(root, path)
        text = open(p).read()
        saved.setdefault(p, text)
        if old not in text:
            sys.exit(f"planted-bugs: '{old.strip()}' not found in {path}: update the script")
        open(p, "w").write(text.replace(old, new))
    try:
        r = subprocess.run(["cargo", "test", "--workspace", "--release", "-q"],
                           cwd=root, capture_output=True, text=True)
    finally:
        for p, text in saved.items():
            open(p, "w").write(text)
    out = r.stdout + r.stderr
    failed = re.findall(r"^test (\S+) \.\.\. FAILED", out, re.M) \
        or re.findall(r"---- (\S+) stdout ----", out)
    binary = re.findall(r"rerun pass `([^`]+)`", out)
    if "could not compile" in out:
        sys.exit(f"planted-bugs: '{name}' does not compile: update the script")
    if r.returncode == 0:
        missed += 1
        print(f"NOT CAUGHT: {name}", flush=True)
    else:
        print(f"caught: {name}: {binary[:1]} {failed[:4]}", flush=True)
sys.exit(1 if missed else 0)
PY
