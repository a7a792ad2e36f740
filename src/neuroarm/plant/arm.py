"""A torque-controlled arm simulated by MuJoCo, and the quantities a controller reads off it.

The arm's physics are MuJoCo's: this module only loads an MJCF model, steps it, and
reports, at the current state,

- ``q``, ``dq``: joint angles [rad] and velocities [rad/s] of the arm's hinge joints,
- ``ee_position``: the end-effector point in world coordinates [m],
- ``jacobian()``: the 3 x n translational Jacobian of that point (``mj_jac``) [m/rad],
- ``inertia()``: the n x n joint-space inertia matrix M(q) (``mj_fullM``) [kg m^2],
- ``gravity()``: g = -qfrc_bias, the generalised gravity + Coriolis force [N m].

Stepping uses MuJoCo's split step: :meth:`Arm.step` applies the torques and runs
``mj_step2`` (integrate), then ``mj_step1`` (kinematics, inertia and bias forces of the
new state). With the Euler integrator this is exactly ``mj_step`` and keeps every
derived quantity above in sync with ``q`` and ``dq`` between steps.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import mujoco
import numpy as np

MODELS_PACKAGE = "neuroarm.plant.models"
STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION


def is_shipped(model: str) -> bool:
    """Whether ``model`` names a model shipped in ``neuroarm/plant/models`` (not a path)."""
    return (
        not model.endswith(".xml")
        and resources.files(MODELS_PACKAGE).joinpath(f"{model}.xml").is_file()
    )


def model_path(model: str) -> Path:
    """Resolve ``model`` to an MJCF file: a name shipped in ``neuroarm/plant/models`` or a path."""
    candidate = Path(model)
    if candidate.suffix == ".xml" and candidate.is_file():
        return candidate
    shipped = resources.files(MODELS_PACKAGE).joinpath(f"{model}.xml")
    if not shipped.is_file():
        available = sorted(
            p.name.removesuffix(".xml")
            for p in resources.files(MODELS_PACKAGE).iterdir()
            if p.name.endswith(".xml")
        )
        raise ValueError(
            f"arm model {model!r} is neither an MJCF file nor a shipped model; "
            f"shipped models: {', '.join(available)}"
        )
    return Path(str(shipped))


class Arm:
    """One MuJoCo model and its data, seen as a serial arm with one motor per hinge joint.

    Parameters
    ----------
    model, data
        The MuJoCo model and its simulation state.
    ee_body
        Name of the (massless) body whose origin is the end-effector point.
    home_keyframe
        Name of the keyframe holding the start pose, used by :meth:`reset`.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        ee_body: str = "EE",
        home_keyframe: str = "home",
    ) -> None:
        if model.opt.integrator != mujoco.mjtIntegrator.mjINT_EULER:
            raise ValueError(
                "Arm: the model must use the Euler integrator (mj_step1/mj_step2 "
                "split stepping equals mj_step only for Euler)"
            )
        self.model = model
        self.data = data
        self.ee_body_id = _named_id(model, mujoco.mjtObj.mjOBJ_BODY, ee_body, "ee_body")
        self.home_key_id = _named_id(model, mujoco.mjtObj.mjOBJ_KEY, home_keyframe, "home_keyframe")
        hinge = mujoco.mjtJoint.mjJNT_HINGE
        self.joint_ids = np.array(
            [j for j in range(model.njnt) if model.jnt_type[j] == hinge], dtype=int
        )
        if len(self.joint_ids) != model.nv or model.nu != model.nv:
            raise ValueError(
                "Arm: the model must have only hinge joints and one motor per joint "
                f"(found {len(self.joint_ids)} hinges, nv={model.nv}, nu={model.nu})"
            )
        self.n_joints = int(model.nv)
        self._jacp = np.zeros((3, model.nv))
        self._mass = np.zeros((model.nv, model.nv))
        self._scratch = mujoco.MjData(model)
        self.reset()

    @classmethod
    def load(cls, model: str, ee_body: str = "EE", home_keyframe: str = "home") -> Arm:
        """Load a shipped model by name (``"jaco2"``, ``"twolink"``) or an MJCF path."""
        mj_model = mujoco.MjModel.from_xml_path(str(model_path(model)))
        return cls(mj_model, mujoco.MjData(mj_model), ee_body, home_keyframe)

    def copy(self) -> Arm:
        """A second arm on the same model with its own, freshly reset state."""
        return Arm(self.model, mujoco.MjData(self.model), self.ee_body_name, self.home_name)

    @property
    def ee_body_name(self) -> str:
        return mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, self.ee_body_id)

    @property
    def home_name(self) -> str:
        return mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_KEY, self.home_key_id)

    @property
    def dt(self) -> float:
        """Physics time step [s]."""
        return float(self.model.opt.timestep)

    @property
    def home_q(self) -> np.ndarray:
        """Start joint angles [rad], from the home keyframe."""
        return self.model.key_qpos[self.home_key_id].copy()

    @property
    def joint_limits(self) -> np.ndarray:
        """(n, 2) lower and upper joint limits [rad]; NaN for an unlimited joint."""
        limits = self.model.jnt_range[self.joint_ids].copy()
        limits[~self.model.jnt_limited[self.joint_ids].astype(bool)] = np.nan
        return limits

    def reset(self) -> None:
        """Put the arm at rest in the home pose and compute the derived quantities."""
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.home_key_id)
        mujoco.mj_step1(self.model, self.data)

    def set_state(self, q: np.ndarray, dq: np.ndarray) -> None:
        """Set joint angles [rad] and velocities [rad/s] and recompute derived quantities."""
        self.data.qpos[:] = q
        self.data.qvel[:] = dq
        mujoco.mj_step1(self.model, self.data)

    def limit_torques(self, limits: np.ndarray) -> None:
        """Clamp every motor's torque to ±``limits`` [N m] (MuJoCo's ctrlrange)."""
        limits = np.asarray(limits, dtype=float)
        if limits.shape != (self.model.nu,) or not (limits > 0).all():
            raise ValueError(
                f"Arm: torque limits must be {self.model.nu} values > 0 [N m], got {limits}"
            )
        self.model.actuator_ctrllimited[:] = 1
        self.model.actuator_ctrlrange[:] = np.stack([-limits, limits], axis=1)

    def get_state(self) -> dict[str, np.ndarray]:
        """Everything the next steps depend on: MuJoCo's integration state and warnings.

        The integration state (``mjSTATE_INTEGRATION``) holds time, qpos, qvel, act,
        the solver's warm start, ctrl, applied forces and mocap poses.
        """
        state = np.empty(mujoco.mj_stateSize(self.model, STATE_SPEC))
        mujoco.mj_getState(self.model, self.data, state, STATE_SPEC)
        warnings = np.array([[w.number, w.lastinfo] for w in self.data.warning], dtype=np.int64)
        return {"physics": state, "warnings": warnings}

    def set_state_from(self, state: dict[str, np.ndarray]) -> None:
        """Restore :meth:`get_state`'s result and recompute the derived quantities."""
        mujoco.mj_setState(self.model, self.data, state["physics"], STATE_SPEC)
        for warning, (number, lastinfo) in zip(self.data.warning, state["warnings"], strict=True):
            warning.number = int(number)
            warning.lastinfo = int(lastinfo)
        mujoco.mj_step1(self.model, self.data)

    def step(self, torque: np.ndarray) -> None:
        """Apply ``torque`` [N m] for one time step, then bring derived quantities up to date."""
        self.data.ctrl[:] = torque
        mujoco.mj_step2(self.model, self.data)
        mujoco.mj_step1(self.model, self.data)

    @property
    def q(self) -> np.ndarray:
        """Joint angles [rad]."""
        return self.data.qpos.copy()

    @property
    def dq(self) -> np.ndarray:
        """Joint velocities [rad/s]."""
        return self.data.qvel.copy()

    @property
    def ee_position(self) -> np.ndarray:
        """End-effector point in world coordinates [m]."""
        return self.data.xpos[self.ee_body_id].copy()

    def jacobian(self) -> np.ndarray:
        """3 x n translational Jacobian of the end-effector point [m/rad]."""
        mujoco.mj_jac(
            self.model,
            self.data,
            self._jacp,
            None,
            self.data.xpos[self.ee_body_id],
            self.ee_body_id,
        )
        return self._jacp.copy()

    def inertia(self) -> np.ndarray:
        """n x n joint-space inertia matrix M(q) [kg m^2]."""
        mujoco.mj_fullM(self.model, self.data, self._mass)
        return self._mass.copy()

    def gravity(self) -> np.ndarray:
        """g = -qfrc_bias: gravity plus Coriolis/centrifugal generalised force [N m]."""
        return -self.data.qfrc_bias.copy()

    def dynamics_at(
        self, q: np.ndarray, dq: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(end-effector position [m], 3 x n Jacobian [m/rad], M(q) [kg m^2], qfrc_bias
        [N m]) at joint angles ``q`` and velocities ``dq``, computed as :meth:`set_state`
        computes them (MuJoCo's ``mj_step1``) but in a scratch copy: this arm's state is
        not touched."""
        scratch = self._scratch
        scratch.qpos[:] = q
        scratch.qvel[:] = dq
        mujoco.mj_step1(self.model, scratch)
        jacobian = np.zeros((3, self.model.nv))
        ee = scratch.xpos[self.ee_body_id]
        mujoco.mj_jac(self.model, scratch, jacobian, None, ee, self.ee_body_id)
        mass = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, scratch, mass)
        return ee.copy(), jacobian, mass, scratch.qfrc_bias.copy()

    def forward_kinematics(self, q: np.ndarray) -> np.ndarray:
        """End-effector position [m] at joint angles ``q``, without touching this arm's state."""
        self._scratch.qpos[:] = q
        mujoco.mj_kinematics(self.model, self._scratch)
        return self._scratch.xpos[self.ee_body_id].copy()

    def warnings(self) -> dict[str, int]:
        """MuJoCo's warning counters that fired (e.g. BADQACC: it reset the state)."""
        names = [n for n in dir(mujoco.mjtWarning) if n.startswith("mjWARN_")]
        counts = {n.removeprefix("mjWARN_"): getattr(mujoco.mjtWarning, n) for n in names}
        return {
            name: int(self.data.warning[int(index)].number)
            for name, index in counts.items()
            if self.data.warning[int(index)].number > 0
        }


class NoSuchName(ValueError):
    """The model has no object of the name an :class:`Arm` parameter gives."""

    def __init__(self, parameter: str, kind: str, name: str) -> None:
        super().__init__(f"Arm: the model has no {kind} named {name!r}")
        self.parameter = parameter  # the Arm parameter (and arm config key) that named it


def _named_id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str, parameter: str) -> int:
    index = mujoco.mj_name2id(model, kind, name)
    if index < 0:
        words = {mujoco.mjtObj.mjOBJ_BODY: "body", mujoco.mjtObj.mjOBJ_KEY: "keyframe"}
        raise NoSuchName(parameter, words.get(kind, "object"), name)
    return index
