#!/usr/bin/env bash
# Installs every Debian 12 package dualpick needs. Idempotent and non-interactive;
# re-running it on a machine that has everything installs nothing.
#   scripts/setup.sh          what the build and the tests need
#   scripts/setup.sh --fuzz   that and clang's libFuzzer (scripts/fuzz.sh)
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev
  liburdfdom-dev liburdfdom-headers-dev
  libmujoco-dev libqhull-dev libosmesa6-dev  # mujoco's CMake config names libqhull_r headers
  libassimp-dev libbullet-dev libbullet-extras-dev  # mesh import, HACD convex decomposition
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libpng-dev ffmpeg
  libpcl-dev  # training clouds: VoxelGrid, PCD io (pulls VTK 9.1, needs MPI C)
  libfcl-dev liboctomap-dev  # collision distances (FCL 0.7; its CMake config names octomap)
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev  # bench ik: the KDL ChainIkSolverPos_NR_JL baseline
  libompl-dev  # the sampling-based planners beside STOMP-New
  ros-core-dev libsensor-msgs-dev libtrajectory-msgs-dev libtf2-ros-dev libmessage-filters-dev  # ROS 1 backend
  python3-rosmaster  # the tests' private loopback ROS master
  libtorch-dev libopencv-dev  # perception: segmentation network (CPU), contours, dataset PNGs
  slurmctld slurmd slurm-client munge parallel  # the scale-out tests' private Slurm, GNU parallel
)
if [[ "${1:-}" == "--fuzz" ]]; then
  PACKAGES+=(clang libclang-rt-14-dev)  # libFuzzer and clang's sanitizer runtimes
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
