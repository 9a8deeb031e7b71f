"""The paper's feature sets: sizes, layout and contents."""

import numpy as np
import pytest

from mpl.core.geometry import slerp
from mpl.method.features import observation_window, trace_window
from mpl.method.interfaces import Observation
from plugins.features import F1, F2


def quat(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis]


def angle_between(a, b):
    return 2 * np.arccos(min(1.0, abs(float(np.dot(a, b)))))


@pytest.fixture
def window():
    rng = np.random.default_rng(0)
    rows = []
    for k in range(6):
        q = quat([0.1 * k, 1, 0.3], 0.2 + 0.1 * k)
        rows.append(np.r_[rng.normal(size=3), q, rng.normal(size=7), [1.5 - 0.1 * k]])
    return np.array(rows)


@pytest.fixture
def context():
    return np.r_[[0.5, -0.2, 0.4], quat([0, 0, 1], 0.4), [0.6, -0.4, 0.45], quat([1, 0, 0], 2.5)]


def test_sizes(window, context):
    assert F1().dim == 29 and F1()(window[-1:], context).shape == (29,)
    assert F2().dim == 175 and F2()(window, context).shape == (175,)
    assert F2()(np.stack([window] * 3), np.stack([context] * 3)).shape == (3, 175)


def test_f1_is_observation_next_and_final(window, context):
    f = F1()(window[-1:], context)
    assert np.array_equal(f[:15], window[-1]) and np.array_equal(f[15:22], context[:7]) and np.array_equal(f[22:29], context[7:])


def test_f2_extends_f1_with_midpoint_differences_and_history(window, context):
    f = F2()(window, context)
    assert np.array_equal(f[:29], F1()(window[-1:], context))
    ee, final = window[-1, :7], context[7:]
    mid = f[29:36]
    assert np.allclose(mid[:3], (ee[:3] + final[:3]) / 2)
    # The midpoint orientation is the slerp halfway point: equally far from both ends, half the way.
    total = angle_between(ee[3:], final[3:])
    assert angle_between(mid[3:], ee[3:]) == pytest.approx(total / 2)
    assert angle_between(mid[3:], final[3:]) == pytest.approx(total / 2)
    assert np.allclose(mid[3:], slerp(ee[3:], final[3:], 0.5))
    assert np.allclose(f[36:43], ee - context[:7]) and np.allclose(f[43:50], ee - final)
    for j in range(1, 6):
        block = f[50 + 25 * (j - 1): 50 + 25 * j]
        older, newer = window[-1 - j], window[-j]
        assert np.array_equal(block[:15], older)
        assert np.allclose(block[15:18], newer[:3] - older[:3]) and np.allclose(block[18:25], newer[7:14] - older[7:14])


def test_slerp_endpoints_and_shorter_arc():
    a, b = quat([0, 0, 1], 0.3), quat([0, 1, 0], 2.0)
    assert np.allclose(slerp(a, b, 0.0), a) and np.allclose(slerp(a, b, 1.0), b)
    assert np.allclose(slerp(a, -b, 0.5), slerp(a, b, 0.5))


def test_window_padding_at_the_episode_start(window, context):
    first = Observation(window[0, :7], window[0, 7:14], window[0, 14:])
    padded = observation_window([first], 6)
    assert padded.shape == (6, 15) and np.all(padded == window[0])
    f = F2()(padded, context)
    for j in range(5):
        assert np.all(f[50 + 25 * j + 15: 50 + 25 * (j + 1)] == 0)  # nothing moved before the start
    assert np.array_equal(trace_window(window, 2, 6), np.r_[window[:1], window[:1], window[:1], window[:3]])
    assert np.array_equal(trace_window(window, 5, 6), window)
