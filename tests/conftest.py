"""Shared fixtures: small packings whose answers are known."""

import numpy as np
import pytest

import tetrapore as tp


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture
def fcc():
    return tp.fcc_packing(cells=2, radius=1.0)
