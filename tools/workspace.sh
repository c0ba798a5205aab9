# Sourced by setup.sh and test.sh: resolve the package dir and the catkin workspace.
# Workspace: $1, else $LAB4_WS, else the workspace this package already sits in (../.. of a src/
# folder), else ~/catkin_ws.
pkg_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${1:-${LAB4_WS:-}}
if [ -z "$ws" ]; then
  if [ "$(basename "$(dirname "$pkg_dir")")" = src ]; then
    ws=$(dirname "$(dirname "$pkg_dir")")
  else
    ws=$HOME/catkin_ws
  fi
fi
mkdir -p "$ws"
ws=$(cd "$ws" && pwd)
# Debian's ROS 1 lives on /usr/bin/python3; another python3 earlier on PATH breaks catkin and rospy.
export PATH=/usr/bin:$PATH
