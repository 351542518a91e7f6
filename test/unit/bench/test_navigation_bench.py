"""The navigation benchmark's peer (filterpy's ExtendedKalmanFilter on the same model) agrees
with the fast filter, so that the speed ratio compares the same computation."""
from __future__ import annotations

from g500_onshore.bench import navigation as bn


def test_filterpy_peer_agrees_with_the_fast_filter_in_lockstep():
    worst, accepted = bn._lockstep_difference(bn.synthetic_samples(400))
    assert worst < 1e-9
    assert accepted == 1.0

