"""The TSP improver is bounded by passes, not wall time, so plans do not depend on load."""
import numpy as np

from coverage_nav.planners import tsp


def random_instance(n, seed):
    p = np.random.default_rng(seed).random((n, 2)) * 30.0
    return np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))


def test_improves_nearest_neighbour_and_converges_within_the_pass_cap():
    dist = random_instance(300, 1)
    order, info = tsp.solve_path(dist, 0)
    assert sorted(order.tolist()) == list(range(300)) and order[0] == 0
    assert info["length"] <= 0.93 * info["nn_length"]
    assert info["passes"] < tsp.MAX_PASSES
    assert tsp.TIME_LIMIT is None


def test_same_answer_when_the_machine_is_slower():
    dist = random_instance(250, 2)
    fast, _ = tsp.solve_path(dist, 0)
    slow, _ = tsp.solve_path(dist, 0, time_limit=120.0)   # a cap that is never reached
    assert np.array_equal(fast, slow)
