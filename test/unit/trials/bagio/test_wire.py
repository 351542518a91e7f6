"""bagio.wire: the hand packing equals the typestore's bytes."""
from __future__ import annotations

import numpy as np

from g500_onshore import interfaces
from g500_onshore.trials.bagio import serialize_navsts

import navsts_samples as ns


def test_serialize_navsts_equals_typestore() -> None:
    rng = np.random.default_rng(1)
    store = interfaces.typestore()
    for i in range(50):
        s = ns.random_sample(rng)
        assert serialize_navsts(s, i) == bytes(store.serialize_ros1(ns.typestore_msg(s, i), ns.NAVSTS))
