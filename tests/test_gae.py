"""GAE as our PPO/TRPO agents compute it: mushroom-rl 1.10.1's ``compute_gae`` on the dataset layout of
``VectorCore`` (``TransitionBuffer.to_dataset``), checked against the recursion of Schulman et al.,
"High-Dimensional Continuous Control Using Generalized Advantage Estimation", ICLR 2016:

    δ_t = r_t + γ V(s'_t) (1 − absorbing_t) − V(s_t)
    A_t = δ_t + γ λ (1 − last_t) A_{t+1},    value target = A_t + V(s_t)

``last`` ends the recursion at every episode end (absorbing or time-out) and at the end of each
world's segment; a time-out (last, not absorbing) still bootstraps from V(s'_t).
"""

import numpy as np
import pytest
from mushroom_rl.utils.dataset import parse_dataset
from mushroom_rl.utils.value_functions import compute_gae

from mushroom_loco.algorithms.vector_core import TransitionBuffer


def first_coordinate(states):
    """V(s) = s[0], shaped (n, 1) like the agents' critic (a ``Regressor`` with output_shape (1,))."""
    return np.asarray(states, dtype=float)[:, :1]


def test_hand_computed_example_with_an_absorbing_end_and_a_time_out():
    gamma, lam = 0.9, 0.5  # γλ = 0.45
    # one world, two episodes: steps 0-1 end absorbing (a fall), steps 2-3 end in a time-out
    s = np.array([[1.0], [2.0], [3.0], [1.0]])
    ss = np.array([[2.0], [4.0], [1.0], [5.0]])
    r = np.array([1.0, 0.0, 2.0, -1.0])
    absorbing = np.array([False, True, False, False])
    last = np.array([False, True, False, True])
    # V = [1, 2, 3, 1], V(s') = [2, 4, 1, 5]
    # t=3 time-out:  δ = -1 + 0.9·5 - 1 = 2.5                  A = 2.5 (bootstraps V(s') = 5)
    # t=2:           δ =  2 + 0.9·1 - 3 = -0.1                 A = -0.1 + 0.45·2.5 = 1.025
    # t=1 absorbing: δ =  0 + 0     - 2 = -2  (V(s') = 4 unused) A = -2 (episode ends)
    # t=0:           δ =  1 + 0.9·2 - 1 = 1.8                  A = 1.8 + 0.45·(-2) = 0.9
    # value targets A + V(s) = [1.9, 0.0, 4.025, 3.5]
    v_target, adv = compute_gae(first_coordinate, s, ss, r, absorbing, last, gamma, lam)
    assert adv.shape == v_target.shape == (4, 1)
    np.testing.assert_allclose(adv[:, 0], [0.9, -2.0, 1.025, 2.5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(v_target[:, 0], [1.9, 0.0, 4.025, 3.5], rtol=0, atol=1e-12)


def reference_gae(buffer: TransitionBuffer, value, gamma: float, lam: float) -> np.ndarray:
    """The recursion above in plain loops over each world's (T,) segment of the (T, N) buffer,
    returned in ``to_dataset``'s order (world 0's segment first)."""
    t_max, n = buffer.size, buffer.rewards.shape[1]
    out = []
    for i in range(n):
        adv = [0.0] * t_max
        for t in reversed(range(t_max)):
            v = float(value(buffer.states[t : t + 1, i])[0, 0])
            v_next = float(value(buffer.next_states[t : t + 1, i])[0, 0])
            delta = buffer.rewards[t, i] + gamma * v_next * (1.0 - buffer.absorbing[t, i]) - v
            segment_ends = buffer.last[t, i] or t == t_max - 1
            adv[t] = delta + (0.0 if segment_ends else gamma * lam * adv[t + 1])
        out.extend(adv)
    return np.array(out)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vector_core_layout_matches_the_reference_recursion(seed):
    rng = np.random.default_rng(seed)
    t_max, n, obs_dim, gamma, lam = 9, 3, 2, 0.99, 0.95
    buffer = TransitionBuffer(n, t_max, obs_dim, act_dim=1)
    for _ in range(t_max):
        absorbing = rng.random(n) < 0.2
        last = absorbing | (rng.random(n) < 0.2)  # VectorCore: last = absorbing or time-out
        buffer.add(
            rng.normal(size=(n, obs_dim)),
            rng.uniform(-1, 1, (n, 1)),
            rng.normal(size=n),
            rng.normal(size=(n, obs_dim)),
            absorbing,
            last,
            {},
        )
    weights, bias = rng.normal(size=(obs_dim, 1)), rng.normal()

    def value(states):
        return np.asarray(states, dtype=float) @ weights + bias

    dataset, _ = buffer.to_dataset()
    s, _, r, ss, absorbing, last = parse_dataset(dataset)
    assert len(dataset) == n * t_max and last.reshape(n, t_max)[:, -1].all()  # segment ends are last
    v_target, adv = compute_gae(value, s, ss, r, absorbing, last, gamma, lam)
    expected = reference_gae(buffer, value, gamma, lam)
    np.testing.assert_allclose(adv[:, 0], expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(v_target[:, 0], expected + value(s)[:, 0], rtol=0, atol=1e-12)


# Corners where mushroom-rl 1.10.1's compute_gae goes beyond or against the recursion above. Neither
# arises in the datasets our agents get (Core and VectorCore set last wherever absorbing is set, and
# at the end of every segment); these tests pin the behaviour so that a change in mushroom-rl shows.


def test_absorbing_without_last_still_bootstraps_from_the_next_state():
    s, ss = np.array([[1.0], [2.0]]), np.array([[2.0], [6.0]])
    r, absorbing, last = np.zeros(2), np.array([True, False]), np.array([False, True])
    _, adv = compute_gae(first_coordinate, s, ss, r, absorbing, last, 0.5, 0.5)
    # A_1 = 0.5·6 - 2 = 1. The recursion: δ_0 = 0 + 0 - 1 = -1, A_0 = -1 + 0.25·1 = -0.75; compute_gae
    # reads `absorbing` only where `last` is set, so δ_0 = 0.5·2 - 1 = 0 and A_0 = 0 + 0.25·1:
    np.testing.assert_array_equal(adv[:, 0], [0.25, 1.0])


def test_the_final_row_ends_a_segment_even_without_last():
    s, ss = np.array([[1.0], [2.0]]), np.array([[2.0], [6.0]])
    r, absorbing, last = np.zeros(2), np.zeros(2, dtype=bool), np.zeros(2, dtype=bool)
    _, adv = compute_gae(first_coordinate, s, ss, r, absorbing, last, 0.5, 0.5)
    # the final row is treated as last (bootstraps V(s') = 6, A_1 = 1): A_0 = 0.5·2 - 1 + 0.25·1
    np.testing.assert_array_equal(adv[:, 0], [0.25, 1.0])


def test_advantages_take_the_value_functions_dtype():
    # the agents' critic returns float32 (MLPNetwork casts to float), so their advantages and
    # value targets are float32 even though rewards are float64
    s = np.array([[1.0], [2.0]])

    def value32(states):
        return first_coordinate(states).astype(np.float32)

    v_target, adv = compute_gae(value32, s, s, np.array([0.1, 0.2]), np.zeros(2), np.ones(2), 0.99, 0.95)
    assert adv.dtype == v_target.dtype == np.float32
