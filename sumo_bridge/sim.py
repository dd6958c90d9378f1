"""The one class that owns a SUMO simulation (libsumo in-process, or TraCI over a socket).

Everything else receives plain data from it. Both backends expose the same API
(``simulation``, ``vehicle``, ``route`` domains), so the code that drives a trial does
not know which one runs. libsumo holds one simulation per process; a second open
:class:`Simulation` with libsumo in the same process is refused.
"""
from __future__ import annotations

import contextlib
import io
import itertools
import os
import sys
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

from .config import TrialConfig
from .errors import ConfigError, SimulationError, SumoUnavailableError

BACKENDS = ("libsumo", "traci")
VTYPES_FILE = Path(str(resources.files("sumo_bridge") / "data" / "vtypes.add.xml"))

_libsumo_owner: "Simulation | None" = None
_labels = itertools.count()


def sumo_command(net_file: str | Path, seed: int, cfg: TrialConfig = TrialConfig(),
                 binary: str = "sumo") -> list[str]:
    """The SUMO command line for one trial (pure). Always carries an explicit ``--seed``."""
    cmd = [
        binary, "--net-file", str(net_file),
        "--additional-files", str(VTYPES_FILE),
        "--step-length", repr(cfg.step_length_s),
        "--seed", str(int(seed)),
        "--collision.action", "warn",
        "--collision.check-junctions", "true",
        "--collision.mingap-factor", "0",
        "--time-to-teleport", "-1",
        "--no-step-log", "true",
        "--duration-log.disable", "true",
        "--no-warnings", "true",
    ]
    if cfg.lateral_resolution_m is not None:
        cmd += ["--lateral-resolution", repr(cfg.lateral_resolution_m)]
    return cmd


def running_libsumo() -> "Simulation | None":
    """The libsumo :class:`Simulation` running in this process, if any (there is at most one)."""
    return _libsumo_owner


def has_display() -> bool:
    """Whether a display is there for sumo-gui (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_gui() -> None:
    """sumo-gui needs a display and its binary; one line naming what is missing."""
    from sumolib import checkBinary
    if not has_display():
        raise ConfigError("sumo-gui needs a display (DISPLAY is not set); write frames instead "
                          "(render_mode='rgb_array', or --gif)")
    binary = checkBinary("sumo-gui")
    if not Path(binary).exists() and not any((Path(d) / binary).exists() for d in os.get_exec_path()):
        raise ConfigError("the sumo-gui binary is not installed; install eclipse-sumo, or write frames instead")


def _import_backend(backend: str):
    if backend not in BACKENDS:
        raise ConfigError(f"unknown SUMO backend {backend!r}; known: {', '.join(BACKENDS)}")
    try:
        if backend == "libsumo":
            import libsumo as mod
        else:
            import traci as mod
    except ImportError as exc:
        raise SumoUnavailableError(f"{backend} is not installed ({exc}); run `pip install -e .`") from None
    return mod


def _start_traci(cmd: list[str], label: str, binary: str = "sumo"):
    """SUMO as a subprocess with a TraCI connection; polls the port every 20 ms instead
    of ``traci.start``'s 1 s sleeps."""
    import subprocess

    import traci
    from sumolib import checkBinary
    from sumolib.miscutils import getFreeSocketPort

    port = getFreeSocketPort()
    extra = ["--start", "--quit-on-end", "--delay", "100"] if binary == "sumo-gui" else []
    proc = subprocess.Popen([checkBinary(binary)] + cmd[1:] + extra + ["--remote-port", str(port)],
                            stdout=subprocess.DEVNULL)
    with contextlib.redirect_stdout(io.StringIO()):  # traci prints every retry
        return traci.connect(port, numRetries=500, proc=proc, waitBetweenRetries=0.02, label=label)


class Simulation:
    """Start, reset (``simulation.load``), step and close one SUMO simulation.

    Usable as a context manager; :meth:`close` is safe to call twice. ``traci_sumo``
    exposes the backend module (``libsumo`` or ``traci``) for the trial runner.
    """

    def __init__(self, net_file: str | Path, trial_cfg: TrialConfig = TrialConfig(),
                 backend: str = "libsumo", gui: bool = False) -> None:
        if gui and backend != "traci":
            raise ConfigError("sumo-gui runs over TraCI: use backend='traci' with gui=True")
        self.gui = gui
        self.net_file = str(net_file)
        self.cfg = trial_cfg
        self.backend = backend
        self.api = _import_backend(backend)
        self._running = False
        self._stepped = False
        self._label = f"gcil{next(_labels)}"

    # -- lifecycle ---------------------------------------------------------------
    def reset(self, seed: int, net_file: str | Path | None = None) -> None:
        """Fresh simulation state for ``seed``: starts SUMO the first time, then reloads.

        ``net_file`` switches the network (one libsumo process can serve every net).
        """
        global _libsumo_owner
        if net_file is not None:
            self.net_file = str(net_file)
        cmd = sumo_command(self.net_file, seed, self.cfg)
        try:
            if not self._running:
                if self.backend == "libsumo":
                    if _libsumo_owner is not None and _libsumo_owner is not self:
                        raise SimulationError("libsumo runs one simulation per process; close the other "
                                              "Simulation first or use backend='traci'")
                    from sumolib import checkBinary
                    self.api.start([checkBinary("sumo")] + cmd[1:])
                    _libsumo_owner = self
                else:
                    self.api = _start_traci(cmd, self._label, "sumo-gui" if self.gui else "sumo")
                self._running = True
            else:
                self.api.load(cmd[1:])
        except SimulationError:
            raise
        except Exception as exc:  # libsumo's exception type cannot be pickled: re-raise ours
            raise SimulationError(f"SUMO failed to start: {exc}") from None
        self._stepped = False

    def step(self) -> None:
        self.api.simulationStep()
        self._stepped = True

    @property
    def time_s(self) -> float:
        return self.api.simulation.getTime()

    def close(self) -> None:
        """End the simulation. Idempotent. Steps once first if nothing has been stepped
        since the last reset (libsumo can crash closing straight after ``moveToXY``)."""
        global _libsumo_owner
        if not self._running:
            return
        self._running = False
        try:
            if not self._stepped:
                self.api.simulationStep()
            self.api.close()
        except Exception:  # closing a dead connection must not mask the original error
            pass
        finally:
            if _libsumo_owner is self:
                _libsumo_owner = None

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - interpreter shutdown order varies
        try:
            self.close()
        except Exception:
            pass


@contextmanager
def sumo_quiet():
    """SUMO's own messages (written by its C++ code to the process's stderr) silenced for a
    trial or an episode (the benchmark, the collector, validation): on city nets it reports every insertion it refuses ("will not be able to
    depart"), which the trial handles (it retries, or the row says why), and hundreds of such
    lines would bury the progress bar and the run's own messages. Python's ``sys.stderr``
    (a policy's own prints) still goes to the terminal."""
    sys.stderr.flush()
    saved, py_stderr = os.dup(2), sys.stderr
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
        # Python's own stderr (a policy's prints, warnings) still reaches the terminal
        sys.stderr = open(os.dup(saved), "w", buffering=1, closefd=True)
        yield
    finally:
        if sys.stderr is not py_stderr:
            sys.stderr.close()
            sys.stderr = py_stderr
        os.dup2(saved, 2)
        os.close(saved)
