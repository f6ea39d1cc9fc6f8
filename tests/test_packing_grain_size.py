"""Grain-size distributions by mass: Dbar, stratified sampling, constructors, errors."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.packing.grain_size import GrainSizeDistribution


def test_culligan2004_mean_diameter_is_the_papers():
    # 0.30 * 1.2 + 0.35 * 0.85 + 0.35 * 0.60 mm: class middles weighted by mass.
    assert tp.culligan2004.mean_diameter == pytest.approx(0.8675e-3, rel=1e-12)


def test_number_fractions_times_mean_cube_give_mass_fractions():
    psd = tp.culligan2004
    # E[d^3] on [1.0, 1.4] mm uniform by number, in closed form.
    cube = np.array([(1.4**4 - 1.0**4) / (4 * 0.4), 0.85**3, 0.60**3]) * 1e-9
    mass = psd.number_fractions * cube
    np.testing.assert_allclose(mass / mass.sum(), [0.30, 0.35, 0.35], rtol=1e-12)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sample_of_800_honours_mass_fractions(seed):
    psd = tp.culligan2004
    d = psd.sample(800, np.random.default_rng(seed))
    assert d.shape == (800,)
    assert d.min() >= 0.6e-3 - 1e-15 and d.max() <= 1.4e-3 + 1e-15
    mass = np.array(
        [
            np.sum(d[(d >= 1.0e-3 - 1e-12)] ** 3),
            np.sum(d[np.isclose(d, 0.85e-3)] ** 3),
            np.sum(d[np.isclose(d, 0.60e-3)] ** 3),
        ]
    )
    np.testing.assert_allclose(mass / np.sum(d**3), [0.30, 0.35, 0.35], atol=0.02)
    np.testing.assert_allclose(psd.mass_fractions_of(d), mass / np.sum(d**3), rtol=1e-12)


def test_sampling_is_deterministic_and_seed_dependent():
    psd = tp.culligan2004
    a = psd.sample(500, np.random.default_rng(3))
    b = psd.sample(500, np.random.default_rng(3))
    c = psd.sample(500, np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_uniform_class_is_uniform_by_number():
    psd = GrainSizeDistribution([(1.0, 1e-3, 2e-3)])
    d = psd.sample(1000, 0)
    # Stratified: exactly one draw in each of 1000 equal sub-intervals.
    k = np.floor((d - 1e-3) / 1e-3 * 1000).astype(int)
    assert sorted(k) == list(range(1000))


def test_from_cumulative_and_lognormal():
    psd = GrainSizeDistribution.from_cumulative([0.5e-3, 1e-3, 2e-3], [0.0, 0.4, 1.0])
    np.testing.assert_allclose(psd.classes[:, 0], [0.4, 0.6])
    assert psd.mean_diameter == pytest.approx(0.4 * 0.75e-3 + 0.6 * 1.5e-3)
    ln = GrainSizeDistribution.lognormal(1e-3, 0.3, classes=10)
    c = ln.classes
    # Classes symmetric in ln(d) about d50: half the mass below the median.
    below = c[c[:, 2] <= 1e-3 * (1 + 1e-12), 0].sum()
    assert below == pytest.approx(0.5, abs=1e-9)
    assert np.allclose(np.log(c[:, 1] * c[::-1, 2]), 2 * np.log(1e-3))


def test_monodisperse():
    psd = GrainSizeDistribution.monodisperse(1e-3)
    assert psd.mean_diameter == 1e-3
    assert np.all(psd.sample(7, 0) == 1e-3)


@pytest.mark.parametrize(
    "classes, match",
    [
        ([(0.5, 1e-3, 2e-3), (0.4, 1e-3, 1e-3)], "sum to 1"),
        ([(1.0, -1e-3, 1e-3)], "> 0"),
        ([(1.0, 2e-3, 1e-3)], "dmin > dmax"),
        ([(-0.1, 1e-3, 1e-3), (1.1, 2e-3, 2e-3)], ">= 0"),
        ([], "at least one"),
    ],
)
def test_bad_distributions_are_rejected(classes, match):
    with pytest.raises(ValueError, match=match):
        GrainSizeDistribution(classes)


@pytest.mark.parametrize("n", [0, -3, 2.5, True])
def test_bad_sample_size(n):
    with pytest.raises(ValueError, match="n must be"):
        tp.culligan2004.sample(n, 0)
