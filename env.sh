# Source me: a shell with ROS 1 (Debian), the catkin workspace and the project's venv.
_cn_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export PATH="/usr/bin:/bin:$PATH"
if [ -f "$_cn_root/.catkin_ws/devel/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_cn_root/.catkin_ws/devel/setup.bash"
fi
if [ -f "$_cn_root/.venv/bin/activate" ]; then
  # shellcheck disable=SC1091
  VIRTUAL_ENV_DISABLE_PROMPT=1 source "$_cn_root/.venv/bin/activate"
fi
export PYTHONPATH="$_cn_root/src${PYTHONPATH:+:$PYTHONPATH}"
export COVERAGE_NAV_ROOT="$_cn_root"
export MPLBACKEND=Agg
unset _cn_root
