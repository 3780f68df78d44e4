#!/usr/bin/env bash
# stereo_uncertainty: the two commands of the README.
#   ./run.sh          installs what is missing (Debian 12), builds, and runs the main job: the reproduction of the
#                     paper's experiments on the built-in systems (tables on stdout, CSV + PNG in out/reproduction)
#   ./run.sh test     installs what is missing, builds, and runs the whole standalone test suite (unit + end-to-end)
#   ./run.sh figures  the reproduction, writing the figures into doc/figures and the table into README.md
#                     (the committed ones), and the design tutorial's maps and budget (doc/figures/design_*.png)
# The build goes to ./build (the tool is build/bin/stereo_uncertainty). Set SU_JOBS to change the parallelism.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake g++ make pkg-config libopencv-dev libeigen3-dev libgtest-dev libbenchmark-dev libboost-math-dev
          zlib1g-dev python3 python3-numpy python3-matplotlib doxygen texlive-binaries libjs-mathjax
          opencv-doc clang libclang-rt-14-dev llvm)
# clang, its sanitizer runtimes and llvm (llvm-symbolizer, for file:line in the reports): test/sanitizers.sh and
# test/fuzz.sh. clang-14 only recommends llvm-14, which --no-install-recommends leaves out.

install_dependencies() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "run.sh: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

build() {
  local jobs="${SU_JOBS:-$(nproc)}"
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSU_WERROR=ON >/dev/null
  cmake --build build -j"$jobs"
}

# The design tutorial's (doc/tutorials/design.markdown) steps 2 and 3: the optimized rig on a 3200 x 2400 px sensor,
# its sigma_z maps and the error budget at its worst point, drawn into doc/figures.
design_figures() {
  local tool=build/bin/stereo_uncertainty out=out/design
  mkdir -p "$out"
  "$tool" design --system rig --vary baseline=100:600,toe_in=0:0.5 \
    --fixed housing_width=100,max_width=600,pixel_pitch=0.003,image_width=3200,image_height=2400 \
    --volume=-80:80:9,-80:80:3,1000:3000:9 --sigma-p 0.5 --samples 20000 \
    --maps-output "$out/maps2.csv" --model-output "$out/rig2.yml" --output "$out/rig2.json"
  "$tool" point --calib "$out/rig2.yml" --point=-80,0,3000 --sigma-p 0.5 --calib-cov samples/data/paper_rig.yml \
    --method linear --budget "$out/budget2.csv" --output "$out/point2.json"
  /usr/bin/python3 samples/reproduce/plot_design.py maps "$out/maps2.csv" doc/figures/design_maps.png \
    "rig: baseline and toe-in optimized (3200x2400 px, sigma_p = 0.5 px)"
  /usr/bin/python3 samples/reproduce/plot_design.py budget "$out/budget2.csv" doc/figures/design_budget.png z \
    "budget of sigma_z at (-80, 0, 3000) mm, optimized rig"
}

install_dependencies
build
# Debian's python3-matplotlib belongs to /usr/bin/python3 (a python3 earlier in PATH may lack it).
case "${1:-main}" in
  main)
    /usr/bin/python3 samples/reproduce/reproduce.py --tool build/bin/stereo_uncertainty --out out/reproduction
    ;;
  figures)
    /usr/bin/python3 samples/reproduce/reproduce.py --tool build/bin/stereo_uncertainty --out out/reproduction \
      --figures doc/figures
    /usr/bin/python3 samples/reproduce/readme_table.py write README.md out/reproduction/summary.json
    design_figures
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"${SU_JOBS:-$(nproc)}"
    ;;
  *)
    echo "usage: ./run.sh [test|figures]" >&2
    exit 2
    ;;
esac
