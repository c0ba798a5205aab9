#!/usr/bin/env bash
# The one test command: unit tests under pytest (no ROS master), then the rostest .test files
# through catkin. Prints a last line "N passed, N failed, N skipped"; exits non-zero on any failure.
set -uo pipefail
. "$(dirname "$0")/workspace.sh"
if [ ! -f "$ws/devel/setup.bash" ]; then
  echo "error: no built workspace at $ws; run tools/setup.sh first" >&2
  exit 2
fi
set +u; . "$ws/devel/setup.bash"; set -u
# The course data: where the README tells users to put it (data/), unless CI passes another folder.
export LAB4_DATA_DIR=${LAB4_DATA_DIR:-$pkg_dir/data}
# ROS nodes advertise themselves by host name; where that name does not resolve (a bare container
# or chroot), every rostest would fail to reach its own node.
if [ -z "${ROS_HOSTNAME:-}${ROS_IP:-}" ] && ! getent hosts "$(hostname)" >/dev/null; then
  export ROS_HOSTNAME=localhost
fi
# What the rostests' nodes write (trajectories, plots, run files), some of it at their shutdown
# after the checker has ended: in a folder of this run's, removed with it.
export LAB4_TEST_OUTPUT=$(mktemp -d -t lab4_rostest_XXXXXX)
trap 'rm -rf "$LAB4_TEST_OUTPUT"' EXIT
results=$ws/build/test_results
rm -rf "$results"
mkdir -p "$results/pytest"

cd "$pkg_dir"
/usr/bin/python3 -m pytest test -p no:cacheprovider --junitxml="$results/pytest/pytest.xml"
pytest_rc=$?
[ $pytest_rc -eq 5 ] && pytest_rc=0   # no test collected is reported by the counts below

if [ ! -f "$LAB4_DATA_DIR/lab4.bag" ]; then
  echo "# no course data at $LAB4_DATA_DIR (put lab4.bag and tag_groundtruth.csv in data/, the FAIRIS" \
       "maze7.xml and maze8.xml in data/fairis/, or set LAB4_DATA_DIR): the tests that need them" \
       "are skipped, and the rostests on lab4.bag not run"
fi
(cd "$ws" && catkin_make run_tests -DLAB4_COURSE_DATA="$LAB4_DATA_DIR")
catkin_test_results --verbose "$results"
catkin_rc=$?

/usr/bin/python3 "$pkg_dir/tools/count_results.py" "$results"
count_rc=$?
[ $pytest_rc -eq 0 ] && [ $catkin_rc -eq 0 ] && [ $count_rc -eq 0 ]
