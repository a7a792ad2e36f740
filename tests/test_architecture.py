"""The package's floors: every import between packages goes down, none goes back up.

Floors, bottom first (docs/explanation/architecture.md): the parameter checks (and the
package data); the arm and the adaptive network; the controller; the task; configs;
the recording of runs; figures; studies; then the entry points (api, cli, sweep, startup). A
function-local import between packages says on its line why it must be lazy.
"""

import ast
import re
from pathlib import Path

import pytest
from conftest import ROOT

PACKAGE = ROOT / "src" / "neuroarm"
FLOORS = [
    {"checks", "data", "blas"},  # data: the rules and published numbers, no code
    {"plant", "adaptation"},
    {"control"},
    {"task"},
    {"config"},
    {"recording"},
    {"viz"},
    {"studies", "benchmarking"},
    {"api", "cli", "sweep", "startup"},
]
FLOOR = {name: level for level, names in enumerate(FLOORS) for name in names}


def package_of(module: str) -> str:
    """``neuroarm.a.b`` -> ``a``; ``neuroarm`` itself -> ``""``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def imports_of(tree: ast.AST) -> list[tuple[ast.stmt, str, bool]]:
    """(statement, imported neuroarm module, inside a function) for every import."""
    found: list[tuple[ast.stmt, str, bool]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inside = in_function or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
            if isinstance(child, ast.ImportFrom) and (child.module or "").startswith("neuroarm"):
                found.append((child, child.module, inside))
            elif isinstance(child, ast.Import):
                found.extend((child, a.name, inside) for a in child.names
                             if a.name.startswith("neuroarm"))  # fmt: skip
            visit(child, inside)

    visit(tree, False)
    return found


def edges(package: Path = PACKAGE) -> list[tuple[str, str, str, int, bool, str]]:
    """(from package, to package, file, line, local, line text) per cross-package import."""
    rows = []
    for path in sorted(package.rglob("*.py")):
        module = ".".join(path.relative_to(package.parent).with_suffix("").parts)
        source = path.read_text()
        lines = source.splitlines()
        for node, target, local in imports_of(ast.parse(source)):
            a, b = package_of(module.removesuffix(".__init__")), package_of(target)
            if a and b and a != b:
                rows.append((a, b, str(path.relative_to(package)), node.lineno, local,
                             lines[node.lineno - 1]))  # fmt: skip
    return rows


def upward(rows) -> list[str]:
    return [f"{f}:{n}: {a} -> {b}" for a, b, f, n, _, _ in rows
            if FLOOR.get(b, -1) > FLOOR.get(a, len(FLOORS))]  # fmt: skip


def test_every_package_has_a_floor():
    modules = {p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    packages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert modules | packages == set(FLOOR), "a new package needs its floor in FLOORS"


def test_no_import_runs_back_up():
    assert upward(edges()) == []


def test_an_upward_import_is_caught(tmp_path):
    """A checks module importing the recording (a floor above) is found, by hand."""
    (tmp_path / "neuroarm" / "checks").mkdir(parents=True)
    (tmp_path / "neuroarm" / "checks" / "x.py").write_text("from neuroarm.recording import a\n")
    (tmp_path / "neuroarm" / "recording").mkdir()
    (tmp_path / "neuroarm" / "recording" / "y.py").write_text("from neuroarm.checks import b\n")
    assert upward(edges(tmp_path / "neuroarm")) == ["checks/x.py:1: checks -> recording"]


STUDIES = PACKAGE / "studies"
# the floors inside studies/, bottom first: what every study stands on (common/ and the
# sources files); the studies that use no other; those that use one of them; the paper's
# study, which names each number's measured cause; the registry and the README's blocks,
# which gather every study
STUDY_FLOORS = [
    {"sources"},  # what a study read and wrote, and its code's digests
    {"common"},
    {"controllers", "distance", "input_map", "learning", "pes_scaling", "precision",
     "prediction", "pretraining", "readings", "variance"},
    {"causes", "default_reading", "input_scaling", "target_sets"},
    {"paper"},
    {"registry", "blocks"},
]  # fmt: skip
STUDY_FLOOR = {name: level for level, names in enumerate(STUDY_FLOORS) for name in names}
GATHERING = STUDY_FLOORS[-1]  # these import every study's writers and blocks


def study_edges(studies: Path) -> list[tuple[str, str, str, str]]:
    """(importing unit, imported unit, imported module within it, ``file:line``) for each
    import between two units of ``studies`` (a unit: a study's folder, or a module beside
    them); the module is the one below the unit (``measure`` of ``distance.measure``), or
    ``""`` for the unit's package itself."""
    rows = []
    for path in sorted(studies.rglob("*.py")):
        rel = path.relative_to(studies)
        unit = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        for node, target, _ in imports_of(ast.parse(path.read_text())):
            parts = target.split(".")
            if parts[:2] != ["neuroarm", "studies"]:
                continue
            if len(parts) > 2:
                found = [(parts[2], parts[3] if len(parts) > 3 else "")]
                if len(parts) == 3 and isinstance(node, ast.ImportFrom):
                    found = [(parts[2], a.name) for a in node.names]
            else:  # from neuroarm.studies import registry
                found = [(a.name, "") for a in node.names]
            rows += [(unit, other, module, f"{rel}:{node.lineno}")
                     for other, module in found if other != unit]  # fmt: skip
    return rows


def upward_in_studies(rows, floors: dict[str, int]) -> list[str]:
    """Each import between units that does not run down a floor (up, or beside)."""
    return [f"{where}: {a} -> {b}" for a, b, _, where in rows
            if floors.get(b, len(floors)) >= floors.get(a, -1)]  # fmt: skip


def offered(studies: Path, unit: str) -> tuple[str, ...]:
    """The modules a study offers the others: ``OFFERS`` in its ``__init__.py``."""
    init = studies / unit / "__init__.py"
    if not init.is_file():
        return ()
    for node in ast.parse(init.read_text()).body:
        if isinstance(node, ast.Assign) and [t.id for t in node.targets] == ["OFFERS"]:
            return tuple(ast.literal_eval(node.value))
    return ()


def undeclared(rows, studies: Path, free: set[str]) -> list[str]:
    """Each import of a study's module that the study does not offer, by any unit but
    those of ``free`` (the common floor is open to all; the gathering floor reads all)."""
    return [f"{where}: {a} -> {b}.{module}" for a, b, module, where in rows
            if b not in free and a not in free and module not in offered(studies, b)]  # fmt: skip


def test_every_study_has_a_floor():
    units = {p.parent.name for p in STUDIES.glob("*/__init__.py")}
    units |= {p.stem for p in STUDIES.glob("*.py") if p.stem != "__init__"}
    assert units == set(STUDY_FLOOR), "a new study needs its floor in STUDY_FLOORS"


def test_no_import_inside_studies_runs_back_up():
    assert upward_in_studies(study_edges(STUDIES), STUDY_FLOOR) == []


def test_a_study_imports_another_only_through_what_it_offers():
    free = STUDY_FLOORS[0] | STUDY_FLOORS[1] | GATHERING
    assert undeclared(study_edges(STUDIES), STUDIES, free) == []


def test_every_offered_module_exists():
    for unit in STUDY_FLOOR:
        for module in offered(STUDIES, unit):
            assert (STUDIES / unit / f"{module}.py").is_file(), f"{unit} offers {module}"


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return tmp_path


def test_imports_against_the_floors_are_caught(tmp_path):
    """By hand: common importing a study, a study importing one beside it and one above
    it, against a study importing common and one below it."""
    studies = _tree(tmp_path, {
        "common/x.py": "from neuroarm.studies.readings import names\n",
        "common/y.py": "from neuroarm.studies.common import stats\n",
        "distance/a.py": "from neuroarm.studies.readings.holdout import f\n",
        "readings/b.py": "from neuroarm.studies.paper import comparison\n",
        "causes/c.py": "from neuroarm.studies.distance.measure import Law\n"
                       "from neuroarm.studies.common.stats import mean_sd\n",
        "registry.py": "from neuroarm.studies.paper import outputs\n",
    })  # fmt: skip
    assert upward_in_studies(study_edges(studies), STUDY_FLOOR) == [
        "common/x.py:1: common -> readings",
        "distance/a.py:1: distance -> readings",
        "readings/b.py:1: readings -> paper",
    ]


def test_a_module_a_study_does_not_offer_is_caught(tmp_path):
    """By hand: distance offers measure, not report; the registry may read either."""
    studies = _tree(tmp_path, {
        "distance/__init__.py": 'OFFERS = ("measure",)\n',
        "causes/a.py": "from neuroarm.studies.distance.measure import Law\n"
                       "from neuroarm.studies.distance import measure\n"
                       "from neuroarm.studies.distance.report import write\n"
                       "from neuroarm.studies.distance import report\n",
        "registry.py": "from neuroarm.studies.distance import report\n",
    })  # fmt: skip
    assert undeclared(study_edges(studies), studies, {"common", "registry"}) == [
        "causes/a.py:3: causes -> distance.report",
        "causes/a.py:4: causes -> distance.report",
    ]


def private_imports(roots: list[Path]) -> list[str]:
    """``file:line: module.name`` for each import of another module's private name
    (``from neuroarm.x import _name``) under ``roots``."""
    found = []
    for root in roots:
        for path in sorted(root.rglob("*.py")):
            for node, target, _ in imports_of(ast.parse(path.read_text())):
                if not isinstance(node, ast.ImportFrom):
                    continue
                where = f"{path.relative_to(root.parent)}:{node.lineno}"
                found += [f"{where}: {target}.{a.name}" for a in node.names
                          if a.name.startswith("_") and not a.name.startswith("__")]  # fmt: skip
    return found


def test_no_module_imports_another_modules_private_name():
    roots = [PACKAGE, ROOT / "tests", ROOT / "benchmarks", ROOT / "analysis", ROOT / "reproduce"]
    assert private_imports(roots) == []


def test_a_private_import_is_caught(tmp_path):
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "x.py").write_text(
        "from neuroarm.task.compiled_step import _control_step, control_step\n"
        "from neuroarm import __version__\n"
    )
    assert private_imports([tmp_path / "pkg"]) == [
        "pkg/x.py:1: neuroarm.task.compiled_step._control_step"
    ]


def test_a_lazy_import_between_packages_says_why():
    silent = [f"{f}:{n}" for _, _, f, n, local, text in edges() if local and "#" not in text]
    assert silent == [], "a function-local import between packages needs a comment why"


@pytest.mark.parametrize("limit", [300])
def test_modules_stay_short(limit):
    long = {str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
            if len(p.read_text().splitlines()) > limit}  # fmt: skip
    assert long == set(), f"modules over {limit} lines"


def test_the_tests_mirror_the_package():
    """Each folder of tests is one of the package's, and no two test files share a
    basename (pytest imports them by it)."""
    tests = ROOT / "tests"
    folders = {
        p.name for p in tests.iterdir() if p.is_dir() and p.name not in ("data", "__pycache__")
    }
    packages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    assert folders <= packages, f"test folders with no package: {sorted(folders - packages)}"
    names = [p.name for p in tests.rglob("test_*.py")]
    assert len(names) == len(set(names)), "two test files share a basename"


def test_no_test_reaches_into_the_entry_scripts():
    """What a test needs lives in the package: no test puts ``benchmarks/`` (or any other
    folder) on ``sys.path``."""
    edit = re.compile(r"sys\.path\.(insert|append)\(")
    files = (ROOT / "tests").rglob("*.py")
    reaching = [str(p.relative_to(ROOT)) for p in files if edit.search(p.read_text())]
    assert reaching == []
