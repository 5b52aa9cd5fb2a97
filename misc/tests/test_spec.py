import pytest

from adversarial_translate.errors import SpecError
from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core.spec import split_pairs


def test_split_keeps_commas_inside_brackets_and_quotes():
    pairs = split_pairs('k=2,planner="lazy_greedy([hff, hcea], preferred=[hff, hcea])",seed=3')
    assert pairs == [("k", "2"), ("planner", "lazy_greedy([hff, hcea], preferred=[hff, hcea])"), ("seed", "3")]
    assert split_pairs("k=1,planner=astar(lmcut(),bound=5)")[1] == ("planner", "astar(lmcut(),bound=5)")


def test_parse_defaults_and_types():
    spec = parse("k=3,method=bruteforce,jobs=2")
    assert (spec.k, spec.method, spec.seed, spec.options["jobs"]) == (3, "bruteforce", 0, 2)
    assert spec.options["planner"] is None


@pytest.mark.parametrize("text, message", [
    ("method=random", "k=INT is required"),
    ("k=-1", "must be >= 0"),
    ("k=two", "expected an integer"),
    ("k=1,method=nope", "unknown method"),
    ("k=1,colour=red", "unknown key 'colour'"),
    ("k=1,k=2", "given twice"),
    ("k=1,planner=astar(lmcut()", "unbalanced"),
    ("k=1,method=bruteforce,jobs=0", "must be >= 1"),
    ("k", "expected key=value"),
    ("k=1,build-time=-1", "expected auto or seconds >= 0"),
    ("k=1,build-time=soon", "expected auto or seconds >= 0"),
])
def test_bad_specs(text, message):
    with pytest.raises(SpecError, match=message.replace("(", r"\(")):
        parse(text)


def test_build_time_takes_auto_zero_or_seconds():
    assert [parse(f"k=1,build-time={value}").options["build-time"] for value in ("auto", "0", "0.0", "2.5")] == \
        ["auto", 0.0, 0.0, 2.5]
    assert parse("k=1").options["build-time"] == "auto"


def test_unknown_key_message_lists_valid_keys():
    with pytest.raises(SpecError) as error:
        parse("k=1,method=random,ops=(x)")
    assert "valid keys: k, method, seed, time-limit" in str(error.value)
