"""Which study of the readings each reading belongs to: a study is one input to the
network (input map x input scaling), ranked, measured and summarised apart."""

from __future__ import annotations

import pandas as pd

from neuroarm.studies.common.reading_names import SPEC_LEVELS


def study_scaling(scaling: str) -> str:
    """The input scaling a screen reading's study was made on: joint_range, or calibrate
    (the clipped scalings: calibrate, and the reference's fixed values)."""
    return "joint_range" if scaling == "joint_range" else "calibrate"


def study_label(input_map: str, scaling: str) -> str:
    """How the report names a study: its input map and its input scaling."""
    return f"input map {input_map}, scaling {scaling}"


def assign_studies(frame: pd.DataFrame) -> pd.DataFrame:
    """Which study each ranked reading belongs to, and, one factor at a time, which
    factor it changes: columns ``study map``, ``study scaling`` and ``changed``.

    A study is one input to the network (map x scaling) with its own three stages. A
    screen reading belongs to the study of its own input. A stage-2 reading belongs to
    the study whose screen choice (the first screen row of that input in ``frame``, which
    is best first) it differs from in exactly one factor, the one it changes: so the
    reference's fixed scaling, one factor from a joint_range cell, stays in that study.
    A stage-3 reading belongs to the study of its quick-scale namesake (the spec reading,
    run only at stage 3 under some inputs, to the study of its own input). A reading that
    is one factor from no cell or from several keeps its own input's study.
    """
    factors = ["load", "geometry", *SPEC_LEVELS]
    own = [(str(r.map), study_scaling(str(r.scaling))) for r in frame.itertuples()]
    cells: dict[tuple[str, str], pd.Series] = {}
    for index, study in zip(frame.index, own, strict=True):
        if frame.stage[index] == "readings_screen":
            cells.setdefault(study, frame.loc[index, factors])
    studies, changed = [], []
    for index, study in zip(frame.index, own, strict=True):
        levels = frame.loc[index, factors]
        change = ""
        if frame.stage[index] == "readings_ofat":
            near = {
                key: [f for f in factors if levels[f] != cell[f]] for key, cell in cells.items()
            }
            one = [key for key, diff in near.items() if len(diff) == 1]
            if len(one) == 1:
                study, change = one[0], near[one[0]][0]
        studies.append(study)
        changed.append(f"{change} {levels[change]}" if change else "")
    assigned = pd.DataFrame(
        {"study map": [s[0] for s in studies], "study scaling": [s[1] for s in studies],
         "changed": changed},
        index=frame.index,
    )  # fmt: skip
    quick = frame.stage != "readings_confirm"
    quick_studies = zip(assigned["study map"][quick], assigned["study scaling"][quick], strict=True)
    namesakes = dict(zip(frame.reading[quick], quick_studies, strict=True))
    for index in frame.index[~quick]:
        if frame.reading[index] in namesakes:
            assigned.loc[index, ["study map", "study scaling"]] = namesakes[frame.reading[index]]
    return assigned
