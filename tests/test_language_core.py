"""The language core: categories, combinators, grammar files, load-time refusals, errors, API."""

from __future__ import annotations

import itertools
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import adverbs
from adverbs.errors import CategorySyntaxError
from adverbs.grammar.files import parse_grammar_text
from adverbs.language import categories, semantics, signs
from adverbs.language.categories import CONJ, Atom, Category, Functor, S

ADVERB = Category.parse(r"S\S")
DEGREE = Category.parse(r"(S\S)/(S\S)")


@pytest.fixture(scope="module")
def fetch():
    return adverbs.load_grammar("fetch-slide")


@pytest.fixture(scope="module")
def ball():
    return adverbs.load_grammar("ball-throw")


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


GRIP = """\
grammar grip
axis grip: tighter / looser
tighter, firmer := S\\S {grip +2}
looser := S\\S {grip -2}
"""


# ----------------------------------------------------------------------------- categories
@pytest.mark.parametrize(
    "text",
    [
        "S",
        "conj",
        r"S\S",
        r"(S\S)/(S\S)",
        r"((S\S)/(S\S))/((S\S)/(S\S))",
        r"(S\S)[conj]",
        r"S[dcl]\NP",
        r"(S/S)\(S/S)",
    ],
)
def test_category_prints_what_it_parses(text):
    category = Category.parse(text)
    assert str(category) == text
    assert Category.parse(str(category)) == category
    assert hash(category) == hash(Category.parse(text))


def test_category_structure_and_operators():
    assert DEGREE == Functor(ADVERB, "/", ADVERB) == ADVERB / ADVERB
    assert ADVERB == (S | S)
    assert ADVERB.result == S and ADVERB.slash == "\\" and ADVERB.argument == S
    assert Category.parse("S/S/S") == (S / S) / S
    assert Category.parse(r"(S\S)[conj]").plain == ADVERB
    assert Atom("S", "dcl") != S


@pytest.mark.parametrize(
    "text, offset", [("", 0), ("(S\\S", 4), ("S\\", 2), ("S)", 1), ("S[", 2), ("(S\\S)[x", 7)]
)
def test_malformed_category_names_the_offset(text, offset):
    with pytest.raises(CategorySyntaxError) as caught:
        Category.parse(text)
    assert caught.value.offset == offset
    assert isinstance(caught.value, adverbs.AdverbError)


def test_category_combinators():
    assert categories.forward(DEGREE, ADVERB) == ADVERB
    assert categories.forward(ADVERB, DEGREE) is None
    assert categories.backward(S, ADVERB) == S
    assert categories.backward(ADVERB, S) is None
    joined = categories.coordinate(ADVERB, ADVERB, (ADVERB,))
    assert str(joined) == r"(S\S)[conj]"
    assert categories.coordinate(joined, ADVERB, (ADVERB,)) == joined
    assert categories.coordinate(ADVERB, joined, (ADVERB,)) is None
    assert categories.coordinate(S, S, (ADVERB,)) is None
    # A degree word takes a plain adverb, never a coordination: this is how it binds tighter.
    assert categories.forward(DEGREE, joined) is None
    # The verb takes a coordination as well as a single adverb.
    assert categories.backward(S, joined) == S


# ----------------------------------------------------------------------------- semantics
def test_sign_combinators_compute_exact_meanings():
    higher = (ADVERB, semantics.Shift((2, 0)))
    left = (ADVERB, semantics.Shift((0, -2)))
    little = (DEGREE, semantics.Scale(1, 2))
    much = (DEGREE, semantics.Scale(3, 2))
    conj = (CONJ, semantics.Coordinator())
    one_higher = signs.forward(little, higher)
    three_left = signs.forward(much, left)
    assert one_higher[0] == ADVERB and one_higher[1].raw == (1, 0)
    both = signs.coordinate(one_higher, conj, three_left, (ADVERB,))
    assert str(both[0]) == r"(S\S)[conj]"
    assert both[1].raw == (Fraction(1), Fraction(-3))
    assert semantics.normalize(both[1].raw) == (Fraction(1, 3), Fraction(-1))
    verb = (S, semantics.Skill("hit"))
    hit = signs.backward(verb, both)
    assert hit[0] == S and semantics.root_shift(hit[1]).raw == (1, -3)
    assert signs.forward(higher, little) is None
    assert signs.backward(higher, verb) is None
    assert signs.coordinate(higher, little, left, (ADVERB,)) is None


def test_exact_arithmetic_over_mixed_denominators():
    third = semantics.Shift.from_fractions([Fraction(1, 3), Fraction(-1, 2)])
    sum_ = third + semantics.Shift((1, 1)).scaled(1, 4)
    assert sum_.raw == (Fraction(1, 3) + Fraction(1, 4), Fraction(-1, 2) + Fraction(1, 4))


# ----------------------------------------------------------------------------- API shape
def test_shipped_grammars(fetch, ball):
    assert adverbs.list_grammars() == ["ball-throw", "fetch-place", "fetch-slide"]
    assert ball.name == "ball-throw" and ball.axes == ("speed", "height")
    assert ball.poles == {"speed": ("faster", "slower"), "height": ("higher", "lower")}
    assert "throw" in ball.verbs and "throw it" in ball.verbs
    assert fetch.name == "fetch-slide" and fetch.axes == ("vertical", "horizontal")
    assert fetch.poles == {"vertical": ("higher", "lower"), "horizontal": ("right", "left")}
    assert {"hit", "hit it", "hit the puck", "slide the puck", "push it"} <= set(fetch.verbs)
    place = adverbs.load_grammar("fetch-place")
    assert place.axes == ("height", "side", "reach")
    assert place.poles == {
        "height": ("higher", "lower"),
        "side": ("right", "left"),
        "reach": ("further", "closer"),
    }
    assert {"place it", "place the block"} <= set(place.verbs)
    # Both share one core file.
    core = [s for s in fetch.sources if s.endswith("core.ccg")]
    assert core and core == [s for s in ball.sources if s.endswith("core.ccg")]
    assert set(map(str, fetch.start_categories)) == {
        "S",
        "S[d]",
        r"S\S",
        r"(S\S)[conj]",
        r"(S\S)[m]",
        r"(S\S)[d]",
        r"(S\S)[dconj]",
        r"(S\S)[dmix]",
        r"(S\S)[c]",
    }


def test_reading_of_the_papers_example(fetch):
    reading = fetch.parse("A little higher and much more to the left")
    assert reading.raw == (Fraction(1), Fraction(-3))
    assert reading.normalized == (Fraction(1, 3), Fraction(-1))
    assert isinstance(reading.vector, np.ndarray) and reading.vector.dtype == np.float64
    np.testing.assert_array_equal(reading.vector, [1 / 3, -1.0])
    np.testing.assert_array_equal(
        fetch.embed("A little higher and much more to the left"), reading.vector
    )
    assert reading.meaning == "1·higher + 3·left"
    text = reading.derivation.to_text()
    assert "<Φ>" in text and ">" in text and r"(S\S)/(S\S)" in text and '"to the left"' in text
    tree = reading.derivation.to_json()
    assert tree["rule"] == "<Φ>" and tree["category"] == r"(S\S)[conj]"
    assert [child["category"] for child in tree["children"]] == [r"S\S", "conj", r"S\S"]
    assert tree["children"][0]["children"][0] == {
        "category": r"(S\S)/(S\S)",
        "word": "A little",
        "column": 1,
        "meaning": "×1/2",
    }


def test_verb_derivation_uses_backward_application(ball):
    reading = ball.parse("throw it a little faster")
    assert reading.raw == (1, 0)
    assert reading.derivation.rules == [">", "<"]
    assert reading.derivation.to_json()["category"] == "S"


def test_degree_binds_tighter_than_and(fetch):
    reading = fetch.parse("much higher and to the left")
    assert reading.raw == (3, -2)
    tree = reading.derivation.to_json()
    assert tree["rule"] == "<Φ>"
    assert tree["children"][0]["rule"] == ">"
    assert [leaf["word"] for leaf in tree["children"][0]["children"]] == ["much", "higher"]
    assert len(fetch.parse_all("much higher and to the left")) == 1


def test_stacked_degree_words_multiply(fetch):
    for first, second in itertools.product(["a little", "much", "more"], repeat=2):
        scale = {"a little": Fraction(1, 2), "much": Fraction(3, 2), "more": Fraction(1)}
        assert fetch.parse(f"{first} {second} higher").raw == (2 * scale[first] * scale[second], 0)
    assert fetch.parse("much much higher").normalized == (1, 0)


def test_lexicon_entries_name_their_source(fetch):
    by_words = {}
    for entry in fetch.lexicon:  # a word list's first entry (some have several categories)
        by_words.setdefault(entry.words, entry)
    left = by_words[("to", "the", "left")]
    assert str(left.category) == r"S\S" and left.meaning.raw == (0, -2)
    path, line = left.source
    assert Path(path).name == "fetch-slide.ccg"
    assert "to the left" in Path(path).read_text().splitlines()[line - 1]
    assert str(by_words[("a", "little", "bit")].category) == r"(S\S)/(S\S)"
    assert all(entry.words == tuple(w.lower() for w in entry.words) for entry in fetch.lexicon)


def test_tokens_have_categories_and_columns(fetch):
    tokens = fetch.tokenize("Hit the puck  a LITTLE bit higher, and left!")
    assert [t.text for t in tokens] == [
        "Hit the puck",
        "a LITTLE bit",
        "higher",
        ", and",
        "left",
        "!",
    ]
    assert [t.column for t in tokens] == [1, 15, 28, 34, 40, 44]
    assert [str(t.category) for t in tokens[:5]] == ["S", r"(S\S)/(S\S)", r"S\S", "conj", r"S\S"]
    assert tokens[-1].kind == "trailing"


@pytest.mark.parametrize("name", ["ball-throw", "fetch-slide", "fetch-place"])
def test_realise_then_parse_gives_the_raw_vector(name):
    grammar = adverbs.load_grammar(name)
    for raw in itertools.product(range(-3, 4), repeat=len(grammar.axes)):
        if any(raw):
            phrase = grammar.realise(raw)
            assert grammar.parse(phrase).raw == tuple(map(Fraction, raw)), phrase


@pytest.mark.parametrize("raw", [[0, 0], [4, 0], [1], [0.5, 1], [True, 0]])
def test_realise_refuses_what_it_cannot_say(fetch, raw):
    with pytest.raises(adverbs.AdverbError):
        fetch.realise(raw)


# ----------------------------------------------------------------------------- phrase errors
def test_unknown_word_suggests_lexicon_words(fetch):
    with pytest.raises(adverbs.UnknownWordError) as caught:
        fetch.parse("a little higer")
    assert caught.value.column == 10
    assert caught.value.suggestions[0] == "higher"
    assert "higher" in caught.value.message


def test_unexpected_word_says_what_could_come_instead(fetch):
    with pytest.raises(adverbs.UnexpectedWordError) as caught:
        fetch.parse("higher much lower")
    error = caught.value
    assert error.column == 8
    assert any("coordinator" in e for e in error.expected)
    assert any("end of the phrase" in e for e in error.expected)
    assert not any("adverb" in e for e in error.expected)


def test_incomplete_phrase_says_what_is_missing(fetch):
    with pytest.raises(adverbs.IncompletePhraseError) as caught:
        fetch.parse("higher and")
    assert caught.value.column == len("higher and")
    assert any("adverb" in e for e in caught.value.expected)


def test_foreign_words_and_wrong_verbs(fetch, ball):
    with pytest.raises(adverbs.ForeignWordError) as caught:
        ball.parse("faster and to the left")
    assert caught.value.column == 12 and "to the left" in caught.value.message
    with pytest.raises(adverbs.WrongSkillError) as caught:
        ball.parse("hit the puck much more to the left")
    assert caught.value.column == 1 and "fetch-slide" in caught.value.message
    with pytest.raises(adverbs.WrongSkillError):
        fetch.parse("throw it a little faster")


def test_negation_is_refused_with_its_reason(fetch):
    with pytest.raises(adverbs.UnknownWordError) as caught:
        fetch.parse("higher and not lower")
    assert caught.value.column == 12 and "negation" in caught.value.message


def test_ambiguous_phrase_error_carries_readings(fetch):
    readings = [fetch.parse("higher"), fetch.parse("lower")]
    error = adverbs.AmbiguousPhraseError("two readings", "x", 1, readings)
    assert error.readings == readings and isinstance(error, adverbs.PhraseError)


def test_error_hierarchy():
    for name in [
        "EmptyPhraseError",
        "UnknownWordError",
        "UnexpectedWordError",
        "IncompletePhraseError",
        "ForeignWordError",
        "WrongSkillError",
        "CancelledPhraseError",
        "AmbiguousPhraseError",
    ]:
        assert issubclass(getattr(adverbs, name), adverbs.PhraseError)
    assert issubclass(adverbs.PhraseError, adverbs.AdverbError)
    assert issubclass(adverbs.GrammarFileError, adverbs.AdverbError)


WEIRD_INPUTS = [
    None,
    3,
    b"higher",
    bytearray(b"\xff\xfe"),
    ["higher"],
    "\x00",
    "\u202e higher",
    "higher\u0301",
    "İ higher",
    "ǅ",
    "higher" * 5000,
    "higher and " * 3000 + "lower",
    "much " * 500 + "higher",
    "\ud800",
    "a\u00a0little higher",
    "ＨＩＧＨＥＲ",
    "higher\n\nlower",
    ",",
    ", and",
    "and",
    "...higher",
    "higher,,lower",
    "to the the left",
    "hit hit",
    "🙂",
    "higher 🙂",
]


@pytest.mark.parametrize("text", WEIRD_INPUTS, ids=range(len(WEIRD_INPUTS)))
def test_nothing_but_the_toolkits_errors_escape(fetch, text):
    for attempt in (fetch.parse, fetch.parse_all, fetch.embed):
        try:
            attempt(text)
        except adverbs.PhraseError as error:
            assert 1 <= error.column <= max(len(text) if isinstance(text, str) else 1, 1)
            assert error.message


def test_huge_phrases_are_refused_quickly(fetch):
    with pytest.raises(adverbs.PhraseTooLongError):
        fetch.parse("higher and " * 100 + "lower")
    with pytest.raises(adverbs.PhraseTooLongError) as caught:
        fetch.parse("x" * 1_000_000)
    assert caught.value.column <= 1_000_000


# ----------------------------------------------------------------------------- grammar files
def test_load_by_path_and_extra_axis_file(tmp_path, ball):
    grip = write(tmp_path, "grip.ccg", GRIP)
    extended = adverbs.load_grammar("ball-throw", extra=[grip])
    assert extended.axes == ("speed", "height", "grip")
    assert extended.parse("a little faster and much firmer").raw == (1, 0, 3)
    for phrase in ["a little faster and much higher", "slower, lower", "throw it faster"]:
        assert extended.parse(phrase).raw[:2] == ball.parse(phrase).raw
        assert extended.parse(phrase).raw[2] == 0
    own = write(
        tmp_path,
        "gripper.ccg",
        "grammar gripper\ninclude core\n"
        + GRIP.split("\n", 1)[1]
        + 'squeeze, "squeeze it" := S {verb}\n',
    )
    gripper = adverbs.load_grammar(str(own))
    assert gripper.name == "gripper" and gripper.axes == ("grip",)
    assert gripper.parse("squeeze it a little looser").raw == (-1,)
    assert str(own) in gripper.sources
    with pytest.raises(adverbs.ForeignWordError):
        gripper.parse("tighter and to the left")


MALFORMED = [
    # (text, line, column, a word of what was expected)
    ("grammar g\naxis grip harder / softer\n", 2, 11, "':'"),
    ("grammar g\naxis grip: harder / softer\nharder := S\\S {grip +2\n", 3, 23, "'}'"),
    ("grammar g\naxis grip: harder / softer\nharder := (S\\S {grip +2}\n", 3, 15, "')'"),
    ("grammar g\naxis grip: harder / softer\nharder S\\S {grip +2}\n", 3, 8, "':='"),
    ("grammar g\naxis grip: harder / softer\nharder := S\\S {grp +2}\n", 3, 16, "grip"),
    ("grammar g\naxis grip: harder / softer\nharder := S\\S {grip}\n", 3, 20, "number"),
    ("grammar g\n\n  include nowhere-at-all\n", 3, 11, "shipped"),
    (
        "grammar g\naxis grip: harder / softer\n"
        "harder := S\\S {grip +2}\nsofter := S\\S {grip -2}\n"
        "much := S\\S {scale 3/2}\n",
        5,
        1,
        "S\\S",
    ),
    ("grammar g\naxis grip: harder / softer\nharder := S\\S {grip +2}\n@\n", 4, 1, "word"),
]


@pytest.mark.parametrize("text, line, column, expected", MALFORMED)
def test_malformed_grammar_file_names_file_line_column(tmp_path, text, line, column, expected):
    path = write(tmp_path, "bad.ccg", text)
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar(str(path))
    error = caught.value
    assert Path(error.path) == path
    assert (error.line, error.column) == (line, column), str(error)
    assert any(expected in e for e in error.expected), error.expected
    assert str(path) in str(error) and f":{line}:{column}" in str(error)


def test_missing_grammar_is_a_grammar_file_error(tmp_path):
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar("no-such-skill")
    assert "ball-throw" in str(caught.value)
    with pytest.raises(adverbs.GrammarFileError):
        adverbs.load_grammar("ball-throw", extra=[tmp_path / "missing.ccg"])
    binary = tmp_path / "binary.ccg"
    binary.write_bytes(b"\xff\xfe\x00grammar")
    with pytest.raises(adverbs.GrammarFileError):
        adverbs.load_grammar(str(binary))


def test_conflicting_entries_are_refused_with_both_named(tmp_path):
    path = write(tmp_path, "twice.ccg", GRIP + "firmer := S\\S {grip +3}\n")
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar(str(path))
    message = str(caught.value)
    assert "conflicting" in message and "'firmer'" in message
    assert f"{path}:3" in message and f"{path}:5" in message
    assert caught.value.line == 5


def test_conflict_across_files_is_refused(tmp_path):
    extra = write(
        tmp_path,
        "clash.ccg",
        "grammar clash\naxis up: rise / sink\nrise, higher := S\\S {up +2}\nsink := S\\S {up -2}\n",
    )
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar("ball-throw", extra=[extra])
    assert "'higher'" in str(caught.value) and "ball-throw.ccg" in str(caught.value)


def test_lexicon_that_makes_the_grammar_ambiguous_is_refused(tmp_path):
    # A post-modifying degree word next to the core's pre-modifying ones: "much tighter still"
    # could be (much tighter) still or much (tighter still).
    path = write(
        tmp_path,
        "still.ccg",
        "grammar still\ninclude core\n"
        + GRIP.split("\n", 1)[1]
        + "still := (S\\S)\\(S\\S) {scale 3/2}\n",
    )
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar(str(path))
    message = str(caught.value)
    assert "ambiguous" in message and "'still'" in message and "'a little'" in message
    assert (caught.value.line, caught.value.column) == (6, 1)
    # Without the core's pre-modifiers the same entry is fine.
    alone = write(
        tmp_path,
        "alone.ccg",
        "grammar alone\nstart S\\S\n"
        + GRIP.split("\n", 1)[1]
        + "still := (S\\S)\\(S\\S) {scale 3/2}\n",
    )
    assert adverbs.load_grammar(str(alone)).parse("tighter still still").raw == (Fraction(9, 2),)


def test_multiword_entry_hiding_a_reading_is_refused(tmp_path):
    path = write(
        tmp_path,
        "hidden.ccg",
        "grammar hidden\ninclude core\n"
        + GRIP.split("\n", 1)[1]
        + '"a lot tighter" := S\\S {grip +4}\n',
    )
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar(str(path))
    message = str(caught.value)
    assert "'a lot tighter'" in message and "'a lot'" in message and "'tighter'" in message
    assert (caught.value.line, caught.value.column) == (6, 1)


def test_pole_word_must_be_an_adverb_of_its_axis(tmp_path):
    path = write(
        tmp_path,
        "poles.ccg",
        "grammar poles\naxis grip: harder / softer\nharder := S\\S {grip +2}\n"
        "softer := S\\S {grip +2}\n",
    )
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar(str(path))
    assert "'softer'" in str(caught.value) and caught.value.line == 2


def test_grammar_text_statements():
    statements = parse_grammar_text(
        'grammar g  # name\n\ntrailing ".", "!"\nhigher, "way up" := S\\S {up +2}\n'
    )
    assert [s.kind for s in statements] == ["grammar", "trailing", "entry"]
    entry = statements[-1]
    assert entry.values[0] == ("higher", "way up") and entry.line == 4


def test_parser_arithmetic_agrees_with_the_semantic_functions(fetch):
    """The parser's integer arithmetic gives what the derivation's semantic functions give."""
    degrees = ["", "a little ", "much ", "much more ", "a bit further ", "much much "]
    adverbs_ = ["higher", "to the left", "lower", "right"]
    count = 0
    for verb in ["", "hit it "]:
        for first, second in itertools.product(itertools.product(degrees, adverbs_), repeat=2):
            phrase = verb + "".join(first) + " and " + "".join(second)
            try:
                reading = fetch.parse(phrase)
            except adverbs.CancelledPhraseError:
                continue
            derived = semantics.root_shift(reading.derivation.root.meaning)
            assert derived.raw == reading.raw, phrase
            assert reading.derivation.to_json()["meaning"] == reading.meaning or verb
            count += 1
    assert count > 1000


def test_a_file_named_like_a_shipped_grammar_does_not_stand_in_for_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "ball-throw").write_text("notes to self\n")
    assert adverbs.load_grammar("ball-throw").parse("a little faster").raw == (1, 0)
    with pytest.raises(adverbs.GrammarFileError):
        adverbs.load_grammar("./ball-throw")
