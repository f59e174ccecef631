"""Configuration: defaults, TOML, --set overrides and one-line errors naming the key."""

from __future__ import annotations

import copy

import pytest

from semisub.config import apply_overrides, config_from_dict, known_keys, load_config
from semisub.errors import ConfigError

from .conftest import EXAMPLE, ROOT


def test_example_matches_table_5_1(example_config):
    c = example_config
    assert c.sea.significant_wave_height == 4.0 and c.sea.segments == 6 and c.sea.segment == 2
    assert c.sea.period is None  # fully developed (Eq. 3.12)
    assert c.superstructure.elements == 4 and c.superstructure.length == 10.0
    assert c.superstructure.area_moment == pytest.approx(0.1 * 0.05**3 / 12)
    assert c.platform.mass == 1.1e8 and c.platform.dofs == ("surge", "pitch")


def test_overrides_are_parsed_as_toml():
    cfg = load_config(EXAMPLE, ["sea.segment=3", "superstructure.youngs_modulus=2.1e11",
                                "sea.convention=standard", 'platform.dofs=["pitch", "surge"]'])
    assert cfg.sea.segment == 3
    assert cfg.superstructure.youngs_modulus == 2.1e11
    assert cfg.sea.convention == "standard"
    assert cfg.platform.dofs == ("surge", "pitch")  # canonical order


def test_models_are_frozen(example_config):
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="frozen"):
        example_config.sea.segment = 4  # type: ignore[misc]
    assert example_config.sea.segment == 2


@pytest.mark.parametrize("override, key", [
    ("sea.significant_wave_height=0", "sea.significant_wave_height"),
    ("sea.significant_wave_height=-2", "sea.significant_wave_height"),
    ("sea.segments=0", "sea.segments"),
    ("sea.segment=7", "sea.segment"),
    ("sea.segment=0", "sea.segment"),
    ("superstructure.elements=0", "superstructure.elements"),
    ("superstructure.length=-1", "superstructure.length"),
    ("superstructure.youngs_modulus=0", "superstructure.youngs_modulus"),
    ("superstructure.mass_per_length=-39.3", "superstructure.mass_per_length"),
    ("platform.mass=0", "platform.mass"),
    ("sea.convention=metric", "sea.convention"),
    ("sea.foo=1", "sea.foo"),
    ("nosuch.key=1", "nosuch.key"),
    ("platform.dofs=[\"surge\", \"spin\"]", "spin"),
    ("sea.period=nan", "sea.period"),
])
def test_bad_values_name_the_key(override, key):
    with pytest.raises(ConfigError) as info:
        load_config(EXAMPLE, [override])
    msg = str(info.value)
    assert key in msg and "\n" not in msg


def test_set_needs_key_value_form():
    with pytest.raises(ConfigError, match="section.key=value"):
        apply_overrides({}, ["sea.segment"])


def test_missing_or_invalid_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[sea\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(bad)


def test_every_key_is_documented():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "config.md").read_text()
    missing = [k for k in known_keys() if f"`{k}`" not in doc]
    assert not missing, f"undocumented config keys: {missing}"


def test_defaults_validate():
    assert config_from_dict({}).sea.segments == 6


@pytest.mark.parametrize("overrides, needles", [
    (["evaluation.segments=[9]", "simulation.time_step=0.5", "simulation.duration=0.2"],
     ["evaluation.segments contains 9", "simulation.time_step = 0.5", "evaluation.single_segment"]),
    (['observer.sensors=["q99"]', "observer.noise_rms=[1.0, 2.0]"],
     ["observer.sensors names 'q99'", "observer.noise_rms has 2 values"]),
    (["evaluation.truth_frequency_range=[1.0, 0.5]", "hydrodynamics.bem_frequencies=[0.5, 0.1, 4]"],
     ["evaluation.truth_frequency_range", "hydrodynamics.bem_frequencies"]),
    (["platform.upper_diameter=60"], ["platform.upper_diameter = 60"]),
])
def test_cross_key_ranges_are_refused_when_loading_all_at_once(overrides, needles):
    """Checks across keys happen in load_config (no model is built), every problem in one line."""
    from semisub.config import load_config

    with pytest.raises(ConfigError) as err:
        load_config(EXAMPLE, overrides)
    msg = str(err.value)
    assert "\n" not in msg
    for n in needles:
        assert n in msg, (n, msg)


@pytest.mark.parametrize("override, needle", [
    ("sea.significant_wave_height=true", "sea.significant_wave_height = true"),
    ("superstructure.elements=true", "superstructure.elements = true"),
    ("platform.mass=1e308", "platform.mass"),
    ("superstructure.youngs_modulus=1e300", "superstructure.youngs_modulus"),
    ("sea.period=1e-9", "sea.period"),
    ("sea.seed=99999999999999999999", "sea.seed"),
    ("simulation.duration=0.001", "at least 10 samples"),
    ("simulation.time_step=0.0001", "samples is not allowed"),
    ('control.modes=[{mode = "elastic 1", bogus = 1}]', "closed_loop_ratio"),
    ("hydrodynamics.bem_frequencies=[0.1, 2.0, 100000]", "count <= 400"),
    ("hydrodynamics.bem_frequencies=[0.1, 2.0, 1]", "2 <= count"),
    # a fixed-length list one short names the list and the length it needs (not a missing index)
    ("superstructure.tip_offset=[1.0]", "superstructure.tip_offset = [1.0] is not allowed: give 2 values (it has 1)"),
    ('platform.members=[{name = "a", end_a = [0.0, 0.0], end_b = [1.0, 0.0, -5.0], diameter = 1.0}]',
     "end_a = [0.0, 0.0] is not allowed: give 3 values (it has 2)"),
    ("evaluation.effort_range=[1.0]", "give 2 values (it has 1)"),
])
def test_unphysical_or_mistyped_values_are_refused_at_load(override, needle):
    """Issue 11 items 6–8 and the message keys: booleans are not numbers, physical inputs are
    bounded to where the numerics hold, a record needs ≥ 10 samples and ≤ 2e6, and an unknown key
    inside [[control.modes]] lists that table's keys."""
    with pytest.raises(ConfigError) as err:
        load_config(EXAMPLE, [override] + (["simulation.duration=1000"] if "0.0001" in override else []))
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_unreadable_configuration_files_are_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b'x = "\xff\xfe"\n')
    for path, needle in ((tmp_path, "is a directory"), (bad, "not UTF-8")):
        with pytest.raises(ConfigError, match=needle):
            load_config(path)


def test_any_single_override_runs_or_is_refused_in_one_line():
    """Issue 11's property: a --set of any key to any of {true, "x", -1, 0, 1e308, nan, [1], {}}
    either designs (model + IMSC + observer, a short record) or is refused with one line naming
    the key; every pair is tried (most are refused at load, so this takes about a second)."""
    from semisub import design_segment, segment_model
    from semisub.config import known_keys
    from semisub.errors import SemisubError

    values = ["true", '"x"', "-1", "0", "1e308", "nan", "[1]", "{}"]
    designed = 0
    for key in known_keys():
        for value in values:
            extra = [] if key == "simulation.duration" else ["simulation.duration=1"]
            try:
                cfg = load_config(EXAMPLE, [f"{key}={value}", *extra])
            except ConfigError as exc:
                assert "\n" not in str(exc) and key.split(".")[-1] in str(exc), (key, value, str(exc))
                continue
            try:
                design_segment(segment_model(cfg))
                designed += 1
            except SemisubError as exc:
                assert "\n" not in str(exc), (key, value, str(exc))
    assert designed > 0


def test_messages_name_the_right_source():
    """Issue 11's message items: a segment override names its own key, not --set; a tiny weight
    is refused by its range, not by a Hamiltonian on the imaginary axis."""
    from semisub.experiment import segment_models
    from semisub.plant import Plant

    cfg = load_config(EXAMPLE, ['evaluation.segment_overrides=[{segment = 3, set = ["bogus"]}]'])
    with pytest.raises(ConfigError, match=r"evaluation.segment_overrides.set 'bogus' is not allowed") as err:
        segment_models(Plant(cfg), [2, 3], 2)
    assert "--set" not in str(err.value)
    with pytest.raises(ConfigError, match=r"weight = 1e-300 is not allowed: must be within \[1e-12"):
        load_config(EXAMPLE, ['control.modes=[{mode = "elastic 1", weight = 1e-300}]'])


def test_one_entry_of_an_array_of_tables_equals_giving_the_whole_array():
    """`control.modes[pitch].weight=5` gives the configuration of the same file with that entry's
    rule replaced by hand (its real_part_shift gone), and picks by label, not by position."""
    import tomllib

    raw = tomllib.loads((ROOT / "examples" / "chapter5.toml").read_text(encoding="utf-8"))
    by_hand = copy.deepcopy(raw)
    entry = next(m for m in by_hand["control"]["modes"] if m["mode"] == "pitch")
    entry.pop("real_part_shift")
    entry["weight"] = 5.0
    by_hand["observer"]["targets"][3] = {"mode": "elastic 2", "added_damping_ratio": 0.1}
    sets = ["control.modes[pitch].weight=5", "observer.targets[ elastic  2 ].added_damping_ratio=0.1"]
    assert apply_overrides(raw, sets) == by_hand
    shuffled = copy.deepcopy(raw)
    shuffled["control"]["modes"].reverse()
    got = apply_overrides(shuffled, sets[:1])["control"]["modes"]
    assert [m for m in got if m["mode"] == "pitch"] == [entry] and len(got) == len(raw["control"]["modes"])
    assert raw["control"]["modes"][1] == {"mode": "pitch", "real_part_shift": -0.0845319}  # the input untouched
    # a positional array: the 2nd section
    secs = {"superstructure": {"sections": [{"z": 0.0, "diameter": 6.0}, {"z": 10.0, "diameter": 5.0}]}}
    assert apply_overrides(secs, ["superstructure.sections[2].diameter=4.5"])["superstructure"]["sections"][1] == \
        {"z": 10.0, "diameter": 4.5}


@pytest.mark.parametrize("item, words", [
    ("control.modes[roll].weight=5", "no entry of control.modes has mode = 'roll' (entries: surge, pitch"),
    ("control.modes[pitch]=5", "name a key of the entry"),
    ("control.modes[pitch.weight=5", "section.array[entry].key=value"),
    ("control.modes[pitch]].weight=5", "section.array[entry].key=value"),
    ("control.modes[].weight=5", "section.array[entry].key=value"),
    ("control[pitch].modes.weight=5", "is not a known key"),
    ("superstructure.sections[1].z=3", "has no entries: give the whole array"),
    ("sea.segment[1].x=3", "sea.segment is not an array of tables"),
    ("control.modes[pitch].wieght=3", "unknown config key"),
    ("control.modes[pitch].weight=1e99", "weight"),
])
def test_hostile_array_entry_overrides_are_refused_in_one_line(item, words):
    with pytest.raises(ConfigError) as err:
        load_config(ROOT / "examples" / "chapter5.toml", [item])
    assert words in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("label", ["0", "3", "99999999999999999999", "-1", "two"])
def test_a_position_outside_the_array_is_refused(label):
    secs = {"superstructure": {"sections": [{"z": 0.0}, {"z": 10.0}]}}
    with pytest.raises(ConfigError, match=r"picked by position here, 1 … 2"):
        apply_overrides(secs, [f"superstructure.sections[{label}].z=1"])


def test_a_duplicated_entry_is_refused_by_name():
    raw = {"control": {"modes": [{"mode": "pitch", "weight": 1.0}, {"mode": "pitch", "weight": 2.0}]}}
    with pytest.raises(ConfigError, match=r"2 entries of control.modes have mode = 'pitch'"):
        apply_overrides(raw, ["control.modes[pitch].weight=3"])


def test_the_cli_takes_an_array_entry_and_refuses_a_missing_one():
    from typer.testing import CliRunner

    from semisub.cli import app

    ok = CliRunner().invoke(app, ["design", str(ROOT / "examples" / "chapter5.toml"), "--json",
                                  "--set", "simulation.duration=20", "--set", "control.modes[elastic 1].weight=40"])
    assert ok.exit_code == 0, ok.output
    bad = CliRunner().invoke(app, ["design", str(ROOT / "examples" / "chapter5.toml"),
                                   "--set", "control.modes[elastic 9].weight=40"])
    assert bad.exit_code == 2 and "Traceback" not in bad.output and "elastic 9" in bad.output


@pytest.mark.parametrize("item, words", [
    ("sea.segment=3\nsea.segment=9", "one override per --set"),
    ('control.modes[pitch].mode="elastic 4"', "which --set cannot change"),
    ("superstructure.sections[٢].z=3", "has no entries"),
])
def test_more_hostile_overrides_from_the_review(item, words):
    with pytest.raises(ConfigError) as err:
        load_config(ROOT / "examples" / "chapter5.toml", [item])
    assert words in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("bad", ["control.modes[pitch].weight=5", [5], [None]])
def test_overrides_from_python_must_be_a_list_of_strings(bad):
    with pytest.raises(ConfigError, match="section.key=value"):
        load_config(ROOT / "examples" / "chapter5.toml", bad)


@pytest.mark.parametrize("item, where", [
    ("control.modes[pitch].nonsense=5", "'control.modes[pitch].nonsense'"),
    ("control.modes[pitch].weight=", "control.modes[pitch].weight = \"\" is not allowed: must be a number, and '' is none"),
    ("control.modes[pitch].weight=true", "control.modes[pitch].weight = true is not allowed: must be a number"),
    ("superstructure.mass_dampers=[{mass = 0.0, frequency = 1.0}]", "superstructure.mass_dampers[1].mass = 0.0"),
])
def test_errors_name_an_entry_as_set_takes_it(item, where):
    """A validation error inside an array of tables names the entry by its label or 1-based position,
    the way --set takes it, not by pydantic's 0-based index (the review found control.modes.1.weight)."""
    with pytest.raises(ConfigError) as err:
        load_config(ROOT / "examples" / "chapter5.toml", [item])
    assert where in str(err.value)


def test_a_section_table_configuration_reads_back_as_it_was_dumped():
    """A resolved configuration with a tower section table survives model_dump → config_from_dict
    (a sweep's workers read it so): the table sets superstructure.length, which used to be dumped as
    the default 10 m and then refused as disagreeing with the table (a sweep of the floating example
    failed before its first case)."""
    from semisub.config import config_from_dict

    cfg = load_config(ROOT / "examples" / "floating_wind.toml")
    assert cfg.superstructure.length == cfg.superstructure.sections[-1].z == 77.6
    again = config_from_dict(cfg.model_dump(mode="json"))
    assert again.model_dump(mode="json") == cfg.model_dump(mode="json")


@pytest.mark.parametrize("override, key", [
    ('sea.significant_wave_height="3"', "sea.significant_wave_height"),
    ('platform.mooring_stiffness=["1", 0, 0, 0, 0, 0]', "platform.mooring_stiffness"),
    ('evaluation.truth_components="60"', "evaluation.truth_components"),
    ('superstructure.tip_offset=[0.0, "1.5"]', "superstructure.tip_offset"),
])
def test_text_in_a_number_key_is_refused_not_converted(override, key):
    """A number given as text (quoted in TOML or in --set) is refused naming the key: pydantic would
    read "3" as 3, so a quoted value's typo-free look hid whatever produced it (the hostile round)."""
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        load_config(None, [override])
    msg = str(info.value)
    assert msg.startswith(f"{key} = ") and "must be a number, not text" in msg and "\n" not in msg, msg


@pytest.mark.parametrize("override, needle", [
    ("evaluation.workerz=2", "unknown config key 'evaluation.workerz' (did you mean 'workers'?)"),
    ("evaluaton.workers=2", "'evaluaton.workers' is not a known key (did you mean 'evaluation'?)"),
    ("superstructure.element=40", "(did you mean 'elements'?)"),
])
def test_a_mistyped_key_is_refused_with_the_nearest_known_one(override, needle):
    """Issue 45: a mistyped key names the nearest known key of its section (or the nearest
    section) beside the list of allowed ones; a name near none gets no guess."""
    from semisub.config import load_config

    with pytest.raises(ConfigError) as err:
        load_config(None, [override])
    assert needle in str(err.value), str(err.value)
    with pytest.raises(ConfigError) as err:
        load_config(None, ["evaluation.zzz=2"])
    assert "did you mean" not in str(err.value)


def test_a_number_as_text_and_an_unclosed_header_are_said_as_they_are(tmp_path):
    """A newcomer's findings: ``--set sea.significant_wave_height=4m`` was told "write it without
    quotes" (there were none: the unit is the problem); an unclosed ``[sea`` was reported by TOML as
    "Cannot declare ('sea',) twice"."""
    with pytest.raises(ConfigError, match="'4m' is none \\(give the number alone, in SI units, without a unit"):
        load_config(EXAMPLE, ["sea.significant_wave_height=4m"])
    with pytest.raises(ConfigError, match="write it without quotes"):
        load_config(EXAMPLE, ['sea.significant_wave_height="4"'])
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text() + "\n[sea\n")
    with pytest.raises(ConfigError, match=r"line \d+: the table header '\[sea' has no closing '\]'"):
        load_config(bad)
