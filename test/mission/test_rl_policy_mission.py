"""The shipped RL policy (models/rl_controller/policy.pt) drives 5 circuit goals through
scripts/bench_navigation: the whole stack in the simulator for minutes, so mission tier."""
import json
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SHIPPED = os.path.join(ROOT, "models", "rl_controller", "policy.pt")


def test_shipped_policy_reaches_goals():
    """Through scripts/bench_navigation, on its own roscore and rospy node: on the session's
    master (after the other ROS test files) the same goals failed 0 of 5 twice in clean-clone
    runs while they passed 4-5 of 5 alone; the cause is not found, a private master keeps
    this a test of the policy."""
    assert os.path.isfile(SHIPPED), f"the shipped policy {SHIPPED} is missing"
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "bench_navigation"), "--controller", "rl",
                           "--world", "circuit", "--goals", "5", "--seed", "3", "--json"],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    assert proc.returncode == 0 and lines, proc.stdout[-2000:] + proc.stderr[-2000:]
    rl = json.loads(lines[-1])["rl"]
    print(rl)
    # Measured 4 and 5 of 5 on these goals: at least 3 of 5, never a collision.
    assert rl["success_rate"] >= 0.6 and rl["collisions"] == 0, rl
