"""The Python optimizers behind the driver's ask/tell protocol (cpgwalk.optimizers), driven here by a loop that
does what the driver does (setup, then ask / evaluate / tell per generation) on a shifted sphere: no simulation.
"""

from __future__ import annotations

import json
import pickle
import random
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from cpgwalk.exceptions import InvalidParameterError, MissingExtraError, ParameterTypeError
from cpgwalk.optimizers import NAMES, check_ask_tell, make

#: A box with the default search space's shape: cm for AX, AY, AZ, Zc, then A_tau, k1, k2, k3.
BOUNDS = np.array([[1, 6], [1, 8], [0.5, 2], [19, 21], [1, 3], [-0.5, 0.5], [-0.5, 0.5], [-1, 0.5]], dtype=np.float64)
#: The sphere's minimum: inside the box, off its centre in every coordinate.
CENTRE = np.array([2.0, 6.5, 0.8, 20.6, 1.4, 0.3, -0.2, -0.7])
#: The sphere test's budget, in evaluations, and the box it searches.
BUDGET = 600
SPHERE_BOX = np.array([[-5.0, 5.0]] * 8)
SPHERE_MIN = np.array([-3.0, -2.0, -1.0, -0.5, 0.5, 1.0, 2.0, 3.5])
#: Best sphere value reached within BUDGET, per optimizer (measured on seeds 0-19 with 600 evaluations:
#: CMA-ES at most 5.3e-3, the GA at most 0.58, Optuna's CMA-ES at most 1.1e-3 on seeds 0-2, random search at
#: least 6.5, so random search reaches none of these).
THRESHOLD = {"cmaes": 1e-2, "ga": 1.0, "optuna-cmaes": 1e-2}

#: Every built-in, with CMA-ES also in its other mode (IPOP restarts and learning-rate adaptation).
BUILTINS: list[tuple[str, dict[str, Any]]] = [
    ("cmaes", {}),
    ("cmaes", {"restarts": 2, "lr_adapt": True}),
    ("ga", {}),
    ("random", {}),
]
IDS = ["cmaes", "cmaes-ipop-lr", "ga", "random"]


def sphere(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(((x - SPHERE_MIN) ** 2).sum(axis=1), dtype=np.float64)


def off_centre(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(((x - CENTRE) ** 2).sum(axis=1), dtype=np.float64)


def flat(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """A constant fitness: CMA-ES's should_stop (no fitness change) fires after a few dozen generations."""
    return np.full(len(x), 1.0e5)


def generations(opt: Any, f: Callable[[NDArray[np.float64]], NDArray[np.float64]], n: int) -> list[NDArray[Any]]:
    """``n`` generations of the driver's loop; the asked populations."""
    asked = []
    for _ in range(n):
        x = np.asarray(opt.ask(), dtype=np.float64)
        asked.append(x)
        opt.tell(x, f(x))
    return asked


def best_within(opt: Any, budget: int, seed: int) -> float:
    """The best sphere value of a run of ``budget`` evaluations (as the driver runs it)."""
    opt.setup(SPHERE_BOX, seed)
    best, used = np.inf, 0
    while used < budget:
        x = np.asarray(opt.ask(), dtype=np.float64)
        f = sphere(x)
        opt.tell(x, f)
        best, used = min(best, float(f.min())), used + len(x)
    return best


@pytest.mark.parametrize("name", ["cmaes", "ga"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_each_optimizer_minimises_the_sphere_beyond_random_search(name: str, seed: int) -> None:
    best = best_within(make(name), BUDGET, seed)
    assert best < THRESHOLD[name]
    assert best_within(make("random"), BUDGET, seed) > max(THRESHOLD.values())


def test_a_third_party_library_runs_through_the_same_protocol() -> None:
    from .optuna_adapter import OptunaCmaEs

    opt = check_ask_tell(OptunaCmaEs())
    assert best_within(opt, BUDGET, 0) < THRESHOLD["optuna-cmaes"]
    assert best_within(make("random"), BUDGET, 0) > THRESHOLD["optuna-cmaes"]
    assert OptunaCmaEs.name == "optuna-cmaes"


@pytest.mark.parametrize(("name", "options"), BUILTINS, ids=IDS)
def test_every_asked_row_is_finite_and_inside_the_bounds(name: str, options: dict[str, Any]) -> None:
    # A wide step (sigma0 2: twice each range) makes CMA-ES sample outside the box, which it must repair.
    opt = make(name, options={**options, "sigma0": 2.0} if name == "cmaes" else options)
    opt.setup(BOUNDS, 3)
    for x in generations(opt, off_centre, 15):
        assert x.ndim == 2 and x.shape[0] >= 1 and x.shape[1] == len(BOUNDS)
        assert np.all(np.isfinite(x))
        assert np.all(x >= BOUNDS[:, 0]) and np.all(x <= BOUNDS[:, 1])


@pytest.mark.parametrize(("name", "options"), BUILTINS, ids=IDS)
def test_the_seed_fixes_the_asks(name: str, options: dict[str, Any]) -> None:
    def run(seed: int) -> list[NDArray[Any]]:
        opt = make(name, options=options)
        opt.setup(BOUNDS, seed)
        return generations(opt, off_centre, 6)

    a, b, c = run(5), run(5), run(6)
    assert all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0]) and not np.array_equal(a[-1], c[-1])


@pytest.mark.parametrize(("name", "options"), BUILTINS, ids=IDS)
def test_a_pickled_optimizer_continues_bit_identically(name: str, options: dict[str, Any]) -> None:
    # CMA-ES with restarts runs on the flat fitness so that a restart falls after the checkpoint.
    f = flat if options.get("restarts") else off_centre
    opt = make(name, options=options)
    opt.setup(BOUNDS, 11)
    generations(opt, f, 30)
    resumed = pickle.loads(pickle.dumps(opt))
    ahead, again = generations(opt, f, 30), generations(resumed, f, 30)
    assert all(np.array_equal(p, q) for p, q in zip(ahead, again, strict=True))
    if options.get("restarts"):
        assert opt.restart >= 1 and ahead[-1].shape[0] > ahead[0].shape[0]  # IPOP: the population doubled


def test_cmaes_restarts_double_the_population_when_it_stops() -> None:
    opt = make("cmaes", options={"restarts": 1})
    opt.setup(BOUNDS, 0)
    sizes = [len(x) for x in generations(opt, flat, 80)]
    assert sizes[0] == 4 + int(np.floor(3 * np.log(len(BOUNDS))))
    assert sizes[-1] == 2 * sizes[0] and opt.restart == 1  # once: restarts=1 is a cap


@pytest.mark.parametrize(("name", "options"), BUILTINS, ids=IDS)
def test_a_run_leaves_the_global_random_states_alone(name: str, options: dict[str, Any]) -> None:
    make(name, options=options)  # imports the library first: only the run is judged
    # The legacy global RNG is what is being guarded, so it is used here on purpose.
    np.random.seed(123)  # noqa: NPY002
    random.seed(123)
    before_np, before_py = pickle.dumps(np.random.get_state()), random.getstate()  # noqa: NPY002
    opt = make(name, options=options)
    opt.setup(BOUNDS, 2)
    generations(opt, off_centre, 5)
    generations(pickle.loads(pickle.dumps(opt)), off_centre, 5)
    assert pickle.dumps(np.random.get_state()) == before_np  # noqa: NPY002
    assert random.getstate() == before_py


@pytest.mark.parametrize(("name", "options"), BUILTINS, ids=IDS)
def test_settings_are_json_and_name_the_options(name: str, options: dict[str, Any]) -> None:
    opt = make(name, options=options)
    assert opt.name == name
    settings = opt.settings()
    assert set(settings) == set(type(opt).OPTIONS)
    assert json.loads(json.dumps(settings)) == settings
    assert all(settings[k] == v for k, v in options.items())


def test_population_sets_each_optimizers_own_size() -> None:
    assert make("cmaes", population=6).settings()["popsize"] == 6
    assert make("ga", population=6).settings()["pop_size"] == 6
    assert make("random", population=6).settings()["batch"] == 6
    for name in ("cmaes", "ga", "random"):
        opt = make(name, population=6)
        opt.setup(BOUNDS, 0)
        assert len(opt.ask()) == 6


def test_the_ga_asks_fewer_rows_when_duplicates_are_eliminated_and_restarts_when_none_are_left() -> None:
    # pymoo's duplicate elimination treats points closer than 1e-16 as equal: a box 1e-15 wide leaves few
    # unique children, one 1e-17 wide none (pymoo would stop; the adapter restarts).
    opt = make("ga")
    opt.setup(np.array([[0.0, 1e-15]] * 2), 0)
    sizes = [len(x) for x in generations(opt, lambda x: x.sum(axis=1), 5)]
    assert min(sizes) >= 1 and max(sizes) <= 20 and min(sizes) < 20
    opt.setup(np.array([[0.0, 1e-17]] * 2), 0)
    sizes = [len(x) for x in generations(opt, lambda x: x.sum(axis=1), 3)]
    assert sizes == [1, 1, 1] and opt.restart == 2


def test_the_names() -> None:
    assert NAMES == ("qea", "cmaes", "ga", "random")


def test_an_unknown_name_is_refused_with_the_names() -> None:
    with pytest.raises(InvalidParameterError, match=r"`optimizer` = 'nope' \(str\): one of qea, cmaes, ga, random"):
        make("nope")
    with pytest.raises(ParameterTypeError, match=r"optimizer: expected a str.*got 3 \(int\)"):
        make(3)  # type: ignore[arg-type]


def test_the_qea_is_native() -> None:
    with pytest.raises(InvalidParameterError, match=r"`optimizer` = 'qea'.*native.*cpgwalk\.optimize"):
        make("qea")


def test_an_unknown_option_is_refused_with_the_accepted_ones() -> None:
    with pytest.raises(
        ParameterTypeError,
        match=r"optimizer_options: unknown option 'sigma' \(str\) for optimizer 'cmaes'; accepted: sigma0, popsize",
    ):
        make("cmaes", options={"sigma": 0.3})
    with pytest.raises(ParameterTypeError, match=r"unknown option 'popsize' .* for optimizer 'ga'; accepted: pop_size"):
        make("ga", options={"popsize": 10})
    with pytest.raises(ParameterTypeError, match=r"optimizer_options: expected a dict.*got \[1\] \(list\)"):
        make("random", options=[1])  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("name", "options", "error", "message"),
    [
        ("cmaes", {"sigma0": 0.0}, InvalidParameterError, r'`optimizer_options\["sigma0"\]` = 0\.0 \(float\)'),
        ("cmaes", {"sigma0": -1.0}, InvalidParameterError, r'`optimizer_options\["sigma0"\]` = -1\.0'),
        ("cmaes", {"sigma0": float("nan")}, InvalidParameterError, r'`optimizer_options\["sigma0"\]` = nan'),
        (
            "cmaes",
            {"sigma0": "0.3"},
            ParameterTypeError,
            r"optimizer_options\[\"sigma0\"\]: expected a float, got '0.3'",
        ),
        ("cmaes", {"popsize": 0}, InvalidParameterError, r'`optimizer_options\["popsize"\]` = 0 \(int\): must be >= 1'),
        ("cmaes", {"popsize": 2.5}, ParameterTypeError, r'optimizer_options\["popsize"\]: expected an int, got 2.5'),
        ("cmaes", {"popsize": True}, ParameterTypeError, r'optimizer_options\["popsize"\]: expected an int, got True'),
        ("cmaes", {"lr_adapt": 1}, ParameterTypeError, r'optimizer_options\["lr_adapt"\]: expected a bool, got 1'),
        ("cmaes", {"restarts": -1}, InvalidParameterError, r'`optimizer_options\["restarts"\]` = -1 \(int\)'),
        (
            "cmaes",
            {"mean": [1.0, float("nan")]},
            InvalidParameterError,
            r'`optimizer_options\["mean"\]` = \[1.0, nan\]',
        ),
        ("ga", {"pop_size": 0}, InvalidParameterError, r'`optimizer_options\["pop_size"\]` = 0 \(int\)'),
        ("ga", {"eliminate_duplicates": "no"}, ParameterTypeError, r"eliminate_duplicates\"\]: expected a bool"),
        ("random", {"batch": -3}, InvalidParameterError, r'`optimizer_options\["batch"\]` = -3 \(int\)'),
    ],
)
def test_a_bad_option_value_is_refused_with_its_name(
    name: str, options: dict[str, Any], error: type, message: str
) -> None:
    with pytest.raises(error, match=message):
        make(name, options=options)


def test_a_bad_population_is_refused() -> None:
    with pytest.raises(InvalidParameterError, match=r"`population` = 0 \(int\): must be >= 1"):
        make("random", population=0)
    with pytest.raises(InvalidParameterError, match=r"`population` = 8 \(int\): optimizer_options\['popsize'\] = 6"):
        make("cmaes", population=8, options={"popsize": 6})


def test_a_start_point_outside_the_bounds_is_refused_at_setup() -> None:
    opt = make("cmaes", options={"mean": [7.0, 2, 1, 20, 2, 0, 0, 0]})
    with pytest.raises(InvalidParameterError, match=r'`optimizer_options\["mean"\]` = \(7.0, .*inside the bounds'):
        opt.setup(BOUNDS, 0)
    opt = make("cmaes", options={"mean": [2.0, 2.0]})
    with pytest.raises(InvalidParameterError, match=r"must have 8 values"):
        opt.setup(BOUNDS, 0)


def test_a_start_point_is_where_cmaes_starts() -> None:
    start = [2.0, 2, 1, 20, 2, 0, 0, 0]
    opt = make("cmaes", options={"mean": start, "sigma0": 1e-6})
    opt.setup(BOUNDS, 0)
    np.testing.assert_allclose(opt.ask(), np.tile(start, (opt.settings()["popsize"] or 10, 1)), atol=1e-4)


def test_the_cmaes_spread_starts_at_sigma0_and_shrinks_on_a_sphere() -> None:
    opt = make("cmaes", options={"sigma0": 0.25})
    assert opt.spread() is None  # no run yet
    opt.setup(SPHERE_BOX, 0)
    np.testing.assert_allclose(opt.spread(), 0.25)  # C starts as the identity, in the unit box
    generations(opt, sphere, 60)
    spread = opt.spread()
    assert spread.shape == (8,) and spread.max() < 0.05  # converging onto the minimum
    # the spread is the distribution's: the asked points lie within a few spreads of the mean, per coordinate
    x = np.asarray(opt.ask(), dtype=np.float64)
    u = (x - SPHERE_BOX[:, 0]) / (SPHERE_BOX[:, 1] - SPHERE_BOX[:, 0])
    assert np.all(np.abs(u - u.mean(axis=0)) < 6 * spread)


def test_an_object_without_ask_and_tell_is_refused() -> None:
    with pytest.raises(ParameterTypeError, match=r"optimizer: expected .* got <object object at .*> \(object\)"):
        check_ask_tell(object())

    class AskOnly:
        def ask(self) -> None: ...

        tell = 3

    with pytest.raises(ParameterTypeError, match=r"AskOnly\) \(no callable tell\)"):
        check_ask_tell(AskOnly())


@pytest.mark.parametrize("name", ["cmaes", "ga", "random"])
def test_misuse_of_setup_ask_tell_is_refused(name: str) -> None:
    opt = make(name)
    with pytest.raises(InvalidParameterError, match=r"ask: call setup"):
        opt.ask()
    with pytest.raises(InvalidParameterError, match=r"`bounds` = .*lo < hi"):
        opt.setup(np.array([[1.0, 0.0]]), 0)
    with pytest.raises(InvalidParameterError, match=r"`bounds` = .*shape \(D, 2\)"):
        opt.setup(np.zeros(3), 0)
    with pytest.raises(InvalidParameterError, match=r"`seed` = -1"):
        opt.setup(BOUNDS, -1)
    opt.setup(BOUNDS, 0)
    with pytest.raises(InvalidParameterError, match=r"tell: called without a pending ask"):
        opt.tell(np.zeros((1, 8)), np.zeros(1))
    x = opt.ask()
    assert np.array_equal(opt.ask(), x)  # asked twice: the same population
    with pytest.raises(InvalidParameterError, match=r"(?s)`x` = .*the population the last ask returned"):
        opt.tell(x + 1e-3, off_centre(x))
    with pytest.raises(InvalidParameterError, match=r"(?s)`fitness` = .*finite values"):
        opt.tell(x, np.full(len(x), np.nan))
    opt.tell(x, off_centre(x))


@pytest.mark.parametrize(
    ("name", "module", "install"),
    [
        ("ga", "pymoo.algorithms.soo.nonconvex.ga", 'pip install "cpgwalk[optimizers]"'),
        ("cmaes", "cmaes", 'pip install "cmaes>=0.11"'),
    ],
)
def test_a_missing_library_names_the_install(
    name: str, module: str, install: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, module, None)  # `import module` raises ImportError
    monkeypatch.delitem(sys.modules, f"cpgwalk.optimizers.{'ga' if name == 'ga' else 'cmaes'}", raising=False)
    with pytest.raises(MissingExtraError, match=re_escape(install)):
        make(name)


def re_escape(text: str) -> str:
    import re

    return re.escape(text)
