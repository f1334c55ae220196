"""Loading MJCF scenes, applying scene parameters and stepping physics (§4.3)."""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from pathlib import Path

import mujoco
import numpy as np

from pschema import library
from pschema.errors import EmbodimentError, UsageError

#: The shipped scenes (inside the installed package, or the checkout's ``scenes/``).
SCENES_DIR = library.root("scenes")
#: The blocks defined in scenes/common/blocks.xml, in id order (object ids are stable per colour).
BLOCK_COLOURS = ("blue", "red", "green", "orange", "purple")
BLOCK_HALF = 0.02
PARK_Z = -0.73


class MJCFError(UsageError):
    """An MJCF file MuJoCo cannot compile; the message starts with ``file:line:``."""


def scene_path(name: str) -> Path:
    """``<dir>/<name>/scene.xml`` from ``$PSCHEMA_SCENES`` first, then the shipped scenes."""
    return library.scene_file(name)


def load_spec(path: Path) -> mujoco.MjSpec:
    """Parse an MJCF file, naming the file and line MuJoCo reports on error."""
    try:
        return mujoco.MjSpec.from_file(str(path))
    except ValueError as exc:
        raise _mjcf_error(path, exc) from None


def compile_spec(spec: mujoco.MjSpec, path: Path) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as exc:
        raise _mjcf_error(path, exc) from None


def _mjcf_error(path: Path, exc: Exception) -> MJCFError:
    from pschema.curriculum.source import display_path  # as the user would type the path

    msg = str(exc).strip()
    flat = " ".join(msg.split())
    m = re.search(r"[Ll]ine (?:number=)?(\d+)", msg)  # MuJoCo's "line N", tinyxml's "Line number=N"
    line = m.group(1) if m else "?"
    missing = re.search(r"Error opening file '([^']+)'", msg)
    if missing:  # an <include> of a file not there: the including file's line is at fault
        ref = missing.group(1)
        inc = _including_file(path, ref)
        where = (inc.parent / ref).resolve()
        return MJCFError(f"{display_path(inc)}:{line}: MJCF error: includes {ref}, which "
                         f"does not exist (no {display_path(where)})")
    fm = re.search(r"[Ff]ile[: ]+'?([^'\n,]+\.xml)", msg)
    file = fm.group(1) if fm else display_path(Path(path))
    return MJCFError(f"{file}:{line}: MJCF error: {flat}")


def _including_file(path: Path, ref: str) -> Path:
    """The file (``path`` or one it includes, itself there) whose text names ``ref``."""
    seen: list[Path] = [Path(path)]
    for f in seen:
        try:
            text = f.read_text(errors="replace")
        except OSError:
            continue
        if f'"{ref}"' in text or f"'{ref}'" in text:
            return f
        for inc in re.findall(r"<include\s+file=[\"']([^\"']+)", text):
            nxt = (f.parent / inc)
            if nxt.is_file() and nxt not in seen:
                seen.append(nxt)
    return Path(path)


def keep_objects(spec: mujoco.MjSpec, objects: Iterable[str]) -> None:
    """Delete the scene blocks not named in ``objects`` (the curriculum's object list)."""
    keep = set(objects)
    for colour in BLOCK_COLOURS:
        if colour not in keep:
            spec.delete(spec.body(colour))


def set_table(spec: mujoco.MjSpec, width: float, depth: float, y0: float) -> None:
    """Resize the table: ``width`` along x centred on 0, ``depth`` along y from ``y0``."""
    g = spec.geom("table")
    g.size = [width / 2, depth / 2, 0.02]
    g.pos = [0.0, y0 + depth / 2, -0.02]


class Physics:
    """A compiled model and its data, plus the free-joint addresses of the blocks."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.objects = [c for c in BLOCK_COLOURS if _has_body(model, c)]
        self.qadr = {
            o: int(model.jnt_qposadr[model.body_jntadr[model.body(o).id]]) for o in self.objects
        }
        self.vadr = {
            o: int(model.jnt_dofadr[model.body_jntadr[model.body(o).id]]) for o in self.objects
        }
        self.geom = {o: model.geom(f"{o}_geom").id for o in self.objects}
        self.body = {o: model.body(o).id for o in self.objects}

    def reset(self) -> None:
        mujoco.mj_resetData(self.model, self.data)
        for i, o in enumerate(self.objects):
            self.set_object(o, (3.0 + 0.2 * i, 3.0, PARK_Z))
        mujoco.mj_forward(self.model, self.data)

    def object_pos(self, name: str) -> np.ndarray:
        a = self.qadr[name]
        return self.data.qpos[a : a + 3].copy()

    def set_object(self, name: str, xyz: Iterable[float], quat: Iterable[float] = (1, 0, 0, 0)) -> None:
        a, v = self.qadr[name], self.vadr[name]
        self.data.qpos[a : a + 3] = list(xyz)
        self.data.qpos[a + 3 : a + 7] = list(quat)
        self.data.qvel[v : v + 6] = 0.0

    def objects_moving(self, tol: float = 2e-3) -> bool:
        """Some block's largest speed component is above ``tol`` (what :meth:`settle` waits
        on, every physics step)."""
        # one numpy call over every block's 6 dofs (issue 28: the loop of one call per block
        # was ~1/3 of the time spent settling): per block the same max (a NaN stays that
        # block's max, never above tol), then "any block"
        key = tuple((o, self.vadr[o]) for o in self.objects)
        if getattr(self, "_dof_key", None) != key:
            self._dof_key = key
            self._dofs = np.array([[v + k for k in range(6)] for _, v in key], dtype=np.intp)
        if not key:
            return False
        return bool((np.abs(self.data.qvel[self._dofs]).max(axis=1) > tol).any())

    def settle(self, max_steps: int = 200, pre: Callable[[], None] | None = None) -> None:
        """Step until the blocks are at rest (the end of a time step, §4.3)."""
        for i in range(max_steps):
            if pre is not None:
                pre()
            mujoco.mj_step(self.model, self.data)
            if i >= 2 and not self.objects_moving():
                break

    def check_warnings(self) -> list[str]:
        out = []
        for i, w in enumerate(self.data.warning):
            if w.number:
                out.append(f"{mujoco.mjtWarning(i).name} x{w.number}")
        return out

    def touching(self, geom: int, objects: Iterable[str], within: float = 0.006) -> list[str]:
        """Blocks within ``within`` m of ``geom``: a touch sensor that exerts no force."""
        fromto = np.zeros(6)
        out = []
        for o in objects:
            g = self.geom[o]
            if mujoco.mj_geomDistance(self.model, self.data, geom, g, within * 2, fromto) < within:
                out.append(o)
        return out


def _has_body(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0


def refuse(reason: str) -> EmbodimentError:
    return EmbodimentError(reason)
