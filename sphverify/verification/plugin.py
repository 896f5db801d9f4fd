"""pytest plugin entry point (``pytest11``); hooks and fixtures live here.

- ``@pytest.mark.convergence(order=2, tol=0.1, norm="l2", behaviour="converges", limit=None,
  baseline=False)`` on a test that returns a :class:`~sphverify.verification.study.ConvergenceStudy`:
  the plugin takes the returned study, fits, classifies and fails the test with a table.
- ``@pytest.mark.sph_operator(behaves_like="gp-asm", operator="mvt", kernel="wendland-c2", tol=1e-10,
  verdicts={"linear": ("converges", inf)}, **verify_operator options)`` on a test that returns a
  user's operator callable: the plugin runs ``verify_operator`` on it and fails the test with
  the report's table unless it behaves like the expected model (``behaves_like=None``: record only).
- fixtures ``sph_level``, ``sph_ladder`` (the h-ladder of the level), ``sph_baseline``,
  ``sph_verify`` (``sph_verify(operator, **the marker's keys) -> OperatorReport``, recorded).
- options (each also an ini key of the same name with ``_``): ``--sph-level``,
  ``--sph-ladder-quick``, ``--sph-ladder-full``, ``--sph-regen``, ``--sph-report``.
- a terminal summary of every study and operator gate; under pytest-xdist the workers send their records to
  the controller through ``workeroutput``.

The logic lives in the sibling modules; this file only wires it to pytest.
"""
from __future__ import annotations

import functools

import pytest

_STATE = pytest.StashKey["_State"]()
_MARKER = ("convergence(order=2, tol=0.1, norm='l2', behaviour='converges', limit=None, "
           "baseline=False): the test returns a sphverify ConvergenceStudy; the sphverify plugin "
           "fits it and fails the test unless it shows the expected behaviour and order")
_OP_MARKER = ("sph_operator(behaves_like=None, operator=None, kernel=..., tol=1e-10, verdicts=None, "
              "**verify_operator options): the test returns a user's operator callable; the sphverify "
              "plugin runs sphverify.verify_operator on it and fails the test unless it behaves like "
              "the expected built-in wall (x operator) and every verdict holds")


class _State:
    """Per-config plugin state (kept in ``config.stash``, not in module globals)."""

    def __init__(self, settings, worker: bool):
        from .report import StudyLog
        self.settings, self.worker, self.log, self.written = settings, worker, StudyLog(), None


def pytest_addoption(parser):
    """Hook: add the ``--sph-*`` options and their ini twins.

    Parameters
    ----------
    parser : pytest.Parser
        pytest's option parser.
    """
    from ._settings import LEVELS, OPTIONS
    group = parser.getgroup("sphverify", "sphverify convergence studies")
    for opt in OPTIONS:
        kw = dict(dest=opt.name, default=None, help=opt.help)
        if opt.kind == "bool":
            kw["action"] = "store_true"
        elif opt.kind == "choice":
            kw["choices"] = LEVELS
        group.addoption(opt.flag, **kw)
        parser.addini(opt.name, help=opt.help, type="string", default="")


def pytest_configure(config):
    """Hook: register the ``convergence`` and ``sph_operator`` markers and resolve the settings of this run.

    Parameters
    ----------
    config : pytest.Config
        pytest's configuration.

    Raises
    ------
    pytest.UsageError
        A bad ``--sph-*`` option or ini value.
    """
    from ..errors import InputError
    from ._settings import resolve
    config.addinivalue_line("markers", _MARKER)
    config.addinivalue_line("markers", _OP_MARKER)
    try:
        settings = resolve(config.getoption, config.getini)
    except InputError as exc:
        raise pytest.UsageError(f"sphverify: {exc}") from None
    config.stash[_STATE] = _State(settings, worker=hasattr(config, "workerinput"))


def _state(config) -> _State:
    return config.stash[_STATE]


@pytest.fixture
def sph_level(request) -> str:
    """The ``--sph-level`` of this run: ``"quick"`` or ``"full"``.

    Parameters
    ----------
    request : pytest.FixtureRequest
        Supplied by pytest.
    """
    return _state(request.config).settings.level


@pytest.fixture
def sph_ladder(request) -> tuple:
    """The h-ladder of the run's level, coarse to fine, e.g. ``(0.1, 0.05, 0.025)`` for quick.

    Usage::

        @pytest.mark.convergence(order=2, tol=0.1)
        def test_mvt_bulk(sph_ladder):
            h = np.array(sph_ladder)
            return ConvergenceStudy(h, errors=my_errors(h))

    Parameters
    ----------
    request : pytest.FixtureRequest
        Supplied by pytest.
    """
    return _state(request.config).settings.ladder


@pytest.fixture
def sph_baseline(request):
    """Compare a study's (p, C, error per h) with ``<test dir>/<module>/<test>.json``.

    Usage: ``sph_baseline.check(study, order_atol=1e-3, constant_rtol=1e-3, errors_rtol=1e-4)``.
    The first run writes the file and fails; later runs compare; ``--sph-regen`` rewrites.

    Parameters
    ----------
    request : pytest.FixtureRequest
        Supplied by pytest.
    """
    return _baseline_for(request.node)


def _baseline_for(item):
    from .baseline import Baseline, baseline_path
    settings = _state(item.config).settings
    return Baseline(baseline_path(item.path, item.name), settings.level, settings.regen)


@pytest.fixture
def sph_verify(request):
    """``sph_verify(operator, **kw) -> OperatorReport``: ``verify_operator`` with the test's gate.

    `kw` are the keys of ``@pytest.mark.sph_operator`` (``kernel`` required; ``behaves_like``,
    ``operator``, ``tol``, ``verdicts`` and the options of ``verify_operator``). The report is
    recorded like a marked test's (summary, ``--sph-report``, JUnit XML); the test fails when
    a given expectation does not hold. Usage::

        def test_my_wall(sph_verify):
            report = sph_verify(my_operator, kernel="wendland-c2", behaves_like="gp-asm")
            assert report.shear_defect("linear", 0.05) < 1e-12

    Parameters
    ----------
    request : pytest.FixtureRequest
        Supplied by pytest.
    """
    def verify(operator, **kw):
        __tracebackhide__ = True
        return _gate_operator(request.node, operator, (), kw, where="sph_verify()")

    return verify


@pytest.hookimpl(wrapper=True)
def pytest_pyfunc_call(pyfuncitem):
    """Hook: run a ``convergence``- or ``sph_operator``-marked test, keep what it returns and judge it.

    Parameters
    ----------
    pyfuncitem : pytest.Function
        The test being called.
    """
    marker = pyfuncitem.get_closest_marker("convergence")
    op_marker = pyfuncitem.get_closest_marker("sph_operator")
    if marker is None and op_marker is None:
        return (yield)
    returned = []
    original = pyfuncitem.obj

    @functools.wraps(original)
    def capture(*args, **kwargs):      # pytest warns on a returned value, so keep it ourselves
        returned.append(original(*args, **kwargs))

    pyfuncitem.obj = capture
    try:
        result = yield
    finally:
        pyfuncitem.obj = original
    __tracebackhide__ = True
    if marker is not None:
        _judge(pyfuncitem, marker, returned[0])
    if op_marker is not None:
        _judge_operator(pyfuncitem, op_marker, returned[0])
    return result


def _judge(item, marker, study) -> None:
    __tracebackhide__ = True
    from ..errors import InputError
    from ._gate import run_gate
    from .study import ConvergenceStudy, Expectation
    if not isinstance(study, ConvergenceStudy):
        pytest.fail(f"sphverify: {item.nodeid} is marked @pytest.mark.convergence but returned "
                    f"{type(study).__name__}; return a sphverify ConvergenceStudy", pytrace=False)
    try:
        exp = Expectation.from_marker(marker.args, marker.kwargs)
    except (InputError, TypeError) as exc:
        pytest.fail(f"sphverify: {item.nodeid}: bad @pytest.mark.convergence: {exc}", pytrace=False)
    state = _state(item.config)
    record, failure = run_gate(study, exp, name=study.name or item.name, nodeid=item.nodeid,
                               level=state.settings.level, baseline=lambda: _baseline_for(item))
    state.log.add(record)
    for key in ("expected", "observed", "fitted", "passed", "order", "constant", "level"):
        item.user_properties.append((f"sphverify_{key}", getattr(record, key)))   # JUnit XML
    _send(item.config, state)
    if failure is not None:
        pytest.fail(failure, pytrace=False)


def _send(config, state) -> None:
    if state.worker:
        config.workeroutput["sphverify"] = state.log.dumps()   # sent to the controller


def _judge_operator(item, marker, operator) -> None:
    __tracebackhide__ = True
    if not callable(operator):
        pytest.fail(f"sphverify: {item.nodeid} is marked @pytest.mark.sph_operator but returned "
                    f"{type(operator).__name__}; return your operator, a callable operator(case) -> array",
                    pytrace=False)
    _gate_operator(item, operator, marker.args, marker.kwargs, where="@pytest.mark.sph_operator")


def _gate_operator(item, operator, args, kwargs, *, where: str):
    """Parse, verify, judge and record one operator (marker and fixture alike); the report."""
    __tracebackhide__ = True
    from ..errors import InputError
    from ._operator_gate import OperatorGate, run_operator_gate   # loads numba: only when used
    try:
        gate = OperatorGate.from_arguments(args, kwargs, where=where)
        report, record, failure = run_operator_gate(operator, gate, nodeid=item.nodeid)
    except InputError as exc:
        bad = f"sphverify: {item.nodeid}: bad {where}: {exc}"
    else:
        bad = None
    if bad is not None:          # outside the except: no "during handling" chain in the failure
        pytest.fail(bad, pytrace=False)
    state = _state(item.config)
    state.log.add_operator(record)
    item.user_properties.extend(record.properties())   # JUnit XML
    _send(item.config, state)
    if failure is not None:
        pytest.fail(failure, pytrace=False)
    return report


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    """xdist controller: merge the records a worker sent.

    Parameters
    ----------
    node : object
        The worker node (its ``workeroutput`` carries the records).
    error : object
        The worker's error, if any (unused).
    """
    output = getattr(node, "workeroutput", None) or {}
    if "sphverify" in output:
        _state(node.config).log.merge(output["sphverify"])


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session):
    """Hook: write the ``--sph-report`` files (controller or single process only).

    Parameters
    ----------
    session : pytest.Session
        The finished session.
    """
    state = session.config.stash.get(_STATE, None)
    if state is None or state.worker or not state.settings.report:
        return
    state.written = state.log.write(state.settings.report)


def pytest_terminal_summary(terminalreporter, config):
    """Hook: list every study and operator gate of the run in the terminal summary.

    Parameters
    ----------
    terminalreporter : pytest.TerminalReporter
        Where to write.
    config : pytest.Config
        pytest's configuration.
    """
    state = config.stash.get(_STATE, None)
    if state is None or state.worker or not (state.log.records or state.log.operators):
        return
    if state.log.records:
        terminalreporter.write_sep("=", "sphverify convergence studies")
        for line in state.log.summary_lines():
            terminalreporter.write_line(line)
    if state.log.operators:
        terminalreporter.write_sep("=", "sphverify operator gates")
        for line in state.log.operator_lines():
            terminalreporter.write_line(line)
    if state.written:
        terminalreporter.write_line(f"sphverify report: {state.written[0]} and {state.written[1]}")
