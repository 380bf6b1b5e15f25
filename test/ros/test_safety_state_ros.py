"""The coordinator's reading of the safety_limiter's /safety/state (issue 20), whichever
type it comes as: coverage_nav/SafetyState, std_msgs/String with JSON; anything else is
no counts (the report's safety fields stay null), and the subscriber survives it."""
import json
import time

import pytest


def _publish_until(pub, msg, feed, timeout=5.0):
    end = time.time() + timeout
    while time.time() < end and feed.counts is None:
        pub.publish(msg)
        time.sleep(0.1)


@pytest.mark.parametrize("kind", ["json", "message"])
def test_safety_counts_are_read_from_either_message_type(ros, kind):
    import rospy
    from std_msgs.msg import String
    from coverage_nav.ros.mission_io import SafetyState
    topic = f"/test_safety_state_{kind}"
    feed = SafetyState(topic)
    try:
        if kind == "json":
            pub = rospy.Publisher(topic, String, queue_size=5)
            msg = String(json.dumps({"state": "slow", "stops": 2, "slowdowns": 5}))
        else:
            from coverage_nav.msg import SafetyState as SafetyStateMsg
            pub = rospy.Publisher(topic, SafetyStateMsg, queue_size=5)
            msg = SafetyStateMsg(state="stop", stops=2, slowdowns=5)
        _publish_until(pub, msg, feed)
        # the message has stop_time and slow_time (0 unless set); this JSON has neither
        assert feed.counts == ((2, 5, None, None) if kind == "json" else (2, 5, 0.0, 0.0))
    finally:
        feed.close()
        pub.unregister()


def test_a_safety_state_without_counts_leaves_them_unknown(ros):
    import rospy
    from std_msgs.msg import Float32, String
    from coverage_nav.ros.mission_io import SafetyState
    feed = SafetyState("/test_safety_state_bad")
    pubs = []
    try:
        pubs.append(rospy.Publisher("/test_safety_state_bad", String, queue_size=5))
        for _ in range(10):
            pubs[0].publish(String("not json"))
            pubs[0].publish(String(json.dumps({"state": "clear"})))
            time.sleep(0.1)
        assert feed.counts is None
        pubs[0].unregister()
        pubs.append(rospy.Publisher("/test_safety_state_bad", Float32, queue_size=5))
        for _ in range(10):
            pubs[1].publish(Float32(3.0))
            time.sleep(0.1)
        assert feed.counts is None
        # ... and it still reads a good one afterwards.
        pubs[1].unregister()
        pubs.append(rospy.Publisher("/test_safety_state_bad", String, queue_size=5))
        _publish_until(pubs[2], String(json.dumps({"stops": 1, "slowdowns": 0})), feed)
        assert feed.counts == (1, 0, None, None)       # no stop_time / slow_time in it
    finally:
        feed.close()
        for p in pubs:
            p.unregister()
