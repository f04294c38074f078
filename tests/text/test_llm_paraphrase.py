"""llm_paraphrases: validated model output, bank fallback."""
import json

import pytest

from t2g_core.domain import taxonomy
from t2g_core.text.chat import ChatError, extract_json
from t2g_core.text.llm_paraphrase import is_valid_paraphrase, llm_paraphrases
from t2g_core.text.paraphrase import paraphrases


class FakeClient:
    name = "fake"

    def __init__(self, reply=None, error=None):
        self.reply, self.error, self.calls = reply, error, []

    def complete(self, messages, *, json_mode=True):
        self.calls.append((messages, json_mode))
        if self.error:
            raise self.error
        return self.reply


MODEL = [
    "Grab the mug by its handle",
    "hold the cup by the grip, please",
    "Take the mug by its body",  # the wrong part
    "Grab the knife by its handle",  # another object
    "Lift the mug at its handle and not the body",  # names the body too
    42,
    "Grab the mug by its handle",  # duplicate
    "x" * 400,
]


def test_only_valid_answers_are_kept_and_the_bank_fills_up():
    client = FakeClient(json.dumps({"paraphrases": MODEL}))
    out = llm_paraphrases("mug", "handle", 5, client, seed=0)
    assert out[:2] == ["Grab the mug by its handle", "hold the cup by the grip, please"]
    assert len(out) == len(set(out)) == 5
    assert set(out[2:]) <= set(paraphrases("mug", "handle", split="train"))
    assert client.calls and client.calls[0][1] is True
    assert "handle" in client.calls[0][0][1]["content"]


def test_prose_around_the_json_is_fine():
    client = FakeClient("Here you go:\n```json\n" + json.dumps(["Pick up the mug by its handle"]) + "\n```")
    assert llm_paraphrases("mug", "handle", 1, client) == ["Pick up the mug by its handle"]


@pytest.mark.parametrize("client", [FakeClient(error=ChatError("openai timed out")), FakeClient("no json here")])
def test_failures_fall_back_to_the_bank(client, caplog):
    out = llm_paraphrases("bottle", "cap", 4, client, seed=2)
    assert out == paraphrases("bottle", "cap", split="train", n=4, seed=2)
    assert caplog.records


def test_no_client_is_the_bank():
    assert llm_paraphrases("bottle", "cap", 3, None, seed=1) == paraphrases("bottle", "cap", n=3, seed=1)


@pytest.mark.parametrize(
    "text, ok",
    [
        ("grasp the pan of the frying pan", True),
        ("grab the skillet by its pan", True),
        ("grab the skillet by its handle", False),
        ("grasp the frying pan", False),
        ("hold the pan by the pan, not the handle", False),
        ("hold the frying pan and the mug by the pan", False),
        ("", False),
    ],
)
def test_validity_rule(text, ok):
    assert is_valid_paraphrase(text, "frying_pan", "pan") is ok


def test_extract_json_forms():
    assert extract_json('{"a": 1}') == {"a": 1}
    assert extract_json('text ```json\n{"a": [1]}\n``` more') == {"a": [1]}
    assert extract_json('the answer: {"a": 2}. done') == {"a": 2}
    with pytest.raises(ChatError):
        extract_json("{a: 1")


def test_the_bank_passes_the_same_check():
    for cat in taxonomy.CATEGORIES:
        for part in cat.parts:
            for split in ("train", "heldout"):
                for text in paraphrases(cat.key, part, split=split, n=30, seed=11):
                    assert is_valid_paraphrase(text, cat.key, part), text
