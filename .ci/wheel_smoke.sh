#!/usr/bin/env bash
# Build the sdist and wheel, install the wheel (not editable) in a fresh venv, and use it from outside the
# source tree as a user would: a tiny gearlift co-design, `gears`, `inspect`, `report`. Also checks that the
# wheel carries every data file of the package (robots, presets, suites): a file left out of package-data
# would only fail on a user's machine.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_ROOT_USER_ACTION=ignore

python -m pip install -q build
python -m build --outdir "$work/dist" "$repo" >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
wheel="$(ls "$work"/dist/*.whl)"
echo "wheel-smoke: built $(basename "$wheel") ($(du -k "$wheel" | cut -f1) KiB) and $(basename "$(ls "$work"/dist/*.tar.gz)")"

python - "$repo" "$wheel" <<'PY'
import pathlib, subprocess, sys, zipfile
repo, wheel = pathlib.Path(sys.argv[1]), sys.argv[2]
tracked = subprocess.run(["git", "-C", str(repo), "ls-files", "src/eacorl"], capture_output=True, text=True,
                         check=True).stdout.split()
data = {p.removeprefix("src/") for p in tracked if not p.endswith(".py")}
missing = sorted(data - set(zipfile.ZipFile(wheel).namelist()))
if missing:
    sys.exit(f"wheel-smoke: the wheel lacks package files: {', '.join(missing)}")
print(f"wheel-smoke: the wheel carries all {len(data)} data files of src/eacorl")
PY

python -m venv "$work/venv"
"$work/venv/bin/pip" install -q "torch==2.13.0" "$wheel"
cd "$work"  # outside the source tree: nothing of the checkout is importable from here
bin="$work/venv/bin"
"$bin/python" - "$repo" <<'PY'
import pathlib, sys, eacorl
where = pathlib.Path(eacorl.__file__).resolve()
if pathlib.Path(sys.argv[1]) in where.parents:
    sys.exit(f"wheel-smoke: eacorl was imported from the checkout ({where}), not the installed wheel")
PY
"$bin/eacorl" --version
tiny=(evolution.generations=2 evolution.population_size=4 evolution.parents=2 env.num_envs=8 env.num_threads=1
      env.episode_length_s=0.4 codesign.base_iterations=3 codesign.adaptation_iterations=2
      "ppo.actor_hidden_dims=[16]" "ppo.critic_hidden_dims=[16]" ppo.update_torch_threads=1)
"$bin/eacorl" codesign --task gearlift --seed 0 --out run "${tiny[@]}" | tail -n 3
test -s run/best.json && test -s run/generations.csv
"$bin/eacorl" gears --design 2,1.5,1,3
robots="$("$bin/python" -c 'import eacorl, pathlib; print(pathlib.Path(eacorl.__file__).parent / "robots")')"
"$bin/eacorl" inspect "$robots/gearlift/gearlift.xml" --design-map "$robots/gearlift/design_map.yaml" \
  --design 2,0.5 | tail -n 5
"$bin/eacorl" report run | tail -n 2
test -s run/report.md
echo "wheel-smoke: passed"
