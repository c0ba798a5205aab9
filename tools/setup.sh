#!/usr/bin/env bash
# One-command set-up on Debian 12: install Debian's ROS 1 packages, put this package in a catkin
# workspace (see workspace.sh for which) and build it with catkin_make.
set -euo pipefail
. "$(dirname "$0")/workspace.sh"
sudo=; [ "$(id -u)" = 0 ] || sudo=sudo
$sudo apt-get update -q
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  $(cat "$pkg_dir/tools/debian-packages.txt")
mkdir -p "$ws/src"
if [ "$(cd "$(dirname "$pkg_dir")" && pwd)" != "$ws/src" ]; then
  if [ -e "$ws/src/lab4" ] && [ ! -L "$ws/src/lab4" ]; then
    echo "error: $ws/src/lab4 exists and is not a link to $pkg_dir; pass another workspace" >&2
    exit 2
  fi
  ln -sfn "$pkg_dir" "$ws/src/lab4"
fi
cd "$ws" && catkin_make
echo "lab4 built in $ws. Next: source $ws/devel/setup.bash"
