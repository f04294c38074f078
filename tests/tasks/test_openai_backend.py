"""The openai back end against a fake OpenAI-compatible server on loopback: answers and every failure."""
from __future__ import annotations

import time

import pytest

from t2g_core.errors import InputError
from t2g_core.tasks import OfflineTaskParser, OpenAIChatClient, OpenAITaskParser, make_task_parser
from t2g_core.tasks.openai_client import _endpoint
from t2g_core.text.chat import ChatError

TIMEOUT = 0.4  # for the tests of timeouts: the "sleep" server answers after 1.5 s
ANSWER_TIMEOUT = 10.0  # for the others: a server that answers must not time out on a loaded machine
SLACK = 0.6  # thread start, offline fallback, a loaded CI machine


def _parser(fake_server, mode: str, *, retries: int = 1, timeout: float = ANSWER_TIMEOUT) -> OpenAITaskParser:
    client = OpenAIChatClient(f"{fake_server.base}/{mode}/v1", "fake-model", timeout=timeout, retries=retries)
    return OpenAITaskParser(client)


@pytest.mark.parametrize("mode", ["good", "fenced", "prose"])
def test_good_answers_are_read(fake_server, mode):
    ans = _parser(fake_server, mode).parse("hand the knife to Sam")
    assert (ans.category, ans.part) == ("knife", "blade")
    assert ans.prompt == "Grasp the blade of the knife"
    assert ans.source == "openai:fake-model"


def test_display_names_become_keys(fake_server):
    ans = _parser(fake_server, "display").parse("fry an egg")
    assert (ans.category, ans.part, ans.prompt) == ("frying_pan", "handle", "Grasp the handle of the frying pan")


def test_clarifying_answer_keeps_prompt_none(fake_server):
    ans = _parser(fake_server, "clarify").parse("do the thing")
    assert ans.prompt is None and ans.part is None
    assert ans.reason == "Which object do you mean?"
    assert ans.source.startswith("openai")


def test_request_is_chat_completion_at_temperature_zero_in_json_mode(fake_server, monkeypatch):
    monkeypatch.setenv("T2G_TEST_KEY", "sk-test")
    client = OpenAIChatClient(f"{fake_server.base}/good/v1", "fake-model", api_key_env="T2G_TEST_KEY")
    OpenAITaskParser(client).parse("cut the bread", "knife")
    req = fake_server.requests[-1]
    assert req["path"] == "/good/v1/chat/completions"
    assert req["body"]["model"] == "fake-model"
    assert req["body"]["temperature"] == 0
    assert req["body"]["response_format"] == {"type": "json_object"}
    assert [m["role"] for m in req["body"]["messages"]] == ["system", "user"]
    assert '"object_in_view": "knife"' in req["body"]["messages"][1]["content"]
    assert req["headers"].get("Authorization") == "Bearer sk-test"


def test_no_key_no_authorization_header(fake_server, monkeypatch):
    monkeypatch.delenv("T2G_ABSENT_KEY", raising=False)
    client = OpenAIChatClient(f"{fake_server.base}/good/v1", "m", api_key_env="T2G_ABSENT_KEY")
    client.complete([{"role": "user", "content": "hi"}])
    assert "Authorization" not in fake_server.requests[-1]["headers"]


@pytest.mark.parametrize(
    "mode, why",
    [
        ("malformed", "no JSON"),
        ("invalid_part", "has no part 'cap'"),
        ("unknown_category", "unknown category 'teapot'"),
        ("wrong_types", "not a string"),
        ("list", "not an object"),
        ("not_chat", "not a chat completion"),
        ("unauthorized", "HTTP 401"),
        ("error500", "HTTP 500"),
        ("sleep", f"timed out after {TIMEOUT:g} s"),
    ],
)
def test_failures_fall_back_to_offline_within_the_time_bound(fake_server, mode, why, caplog):
    parser = _parser(fake_server, mode, timeout=TIMEOUT if mode == "sleep" else ANSWER_TIMEOUT)
    t0 = time.monotonic()
    ans = parser.parse("hand me the knife")
    elapsed = time.monotonic() - t0
    offline = OfflineTaskParser().parse("hand me the knife")
    assert (ans.category, ans.part, ans.prompt) == (offline.category, offline.part, offline.prompt)
    assert ans.source.startswith("offline (fallback: openai")
    assert why in ans.source
    assert elapsed < parser.client.max_seconds + SLACK
    assert any("answering offline" in r.getMessage() for r in caplog.records)


def test_connection_refused_falls_back(closed_port_url):
    parser = OpenAITaskParser(OpenAIChatClient(closed_port_url, "m", timeout=TIMEOUT, retries=1))
    t0 = time.monotonic()
    ans = parser.parse("cut the apple")
    assert time.monotonic() - t0 < parser.client.max_seconds + SLACK
    assert (ans.category, ans.part) == ("knife", "handle")
    assert "unreachable" in ans.source and ans.source.startswith("offline (fallback:")


def test_timeouts_are_retried_but_bounded_in_total(fake_server):
    parser = _parser(fake_server, "sleep", retries=2, timeout=0.3)
    before = fake_server.counts.get("sleep", 0)
    t0 = time.monotonic()
    ans = parser.parse("hand me the knife")
    elapsed = time.monotonic() - t0
    assert elapsed < 0.3 * 3 + SLACK
    assert elapsed >= 0.3 * 2  # it did try again
    assert fake_server.counts["sleep"] - before == 3
    assert "(3 attempts)" in ans.source


def test_server_errors_are_retried(fake_server):
    ans = _parser(fake_server, "flaky", retries=1).parse("hand me the knife")
    assert ans.source == "openai:fake-model"
    assert fake_server.counts["flaky"] == 2


def test_client_errors_are_not_retried(fake_server):
    before = fake_server.counts.get("unauthorized", 0)
    _parser(fake_server, "unauthorized", retries=3).parse("cut the apple")
    assert fake_server.counts["unauthorized"] - before == 1


def test_server_without_json_mode_is_asked_again_without_it(fake_server):
    ans = _parser(fake_server, "no_json_mode", retries=0).parse("hand me the knife")
    assert ans.source == "openai:fake-model"
    bodies = [r["body"] for r in fake_server.requests if r["path"].startswith("/no_json_mode")]
    assert "response_format" in bodies[-2] and "response_format" not in bodies[-1]


def test_answer_for_another_object_than_the_one_in_view_is_rejected(fake_server):
    ans = _parser(fake_server, "good").parse("hand it over", category="hammer")
    assert ans.source.startswith("offline (fallback: openai named the 'knife'")
    assert (ans.category, ans.part) == ("hammer", "head")


def test_known_parts_extend_what_the_model_may_answer(fake_server):
    client = OpenAIChatClient(f"{fake_server.base}/unknown_category/v1", "m", timeout=ANSWER_TIMEOUT)
    ans = OpenAITaskParser(client, known_parts={"teapot": ("spout", "handle", "lid")}).parse("pour tea")
    assert (ans.category, ans.part, ans.prompt) == ("teapot", "spout", "Grasp the spout of the teapot")
    assert "teapot" in fake_server.requests[-1]["body"]["messages"][0]["content"]


def test_client_raises_only_chat_error(closed_port_url):
    with pytest.raises(ChatError):
        OpenAIChatClient(closed_port_url, "m", timeout=0.2, retries=0).complete([{"role": "user", "content": "x"}])


@pytest.mark.parametrize(
    "base, url",
    [
        ("http://h:1/v1", "http://h:1/v1/chat/completions"),
        ("http://h:1/v1/", "http://h:1/v1/chat/completions"),
        ("http://h:1", "http://h:1/v1/chat/completions"),
        ("http://h:1/v1/chat/completions", "http://h:1/v1/chat/completions"),
    ],
)
def test_endpoint_from_base_url(base, url):
    assert _endpoint(base) == url


@pytest.mark.parametrize(
    "kwargs", [{"base_url": "ftp://x"}, {"base_url": "localhost:8000"}, {"timeout": 0}, {"retries": -1}, {"model": ""}]
)
def test_bad_settings_raise_input_error(kwargs):
    args = {"base_url": "http://127.0.0.1:1/v1", "model": "m", **kwargs}
    with pytest.raises(InputError):
        OpenAIChatClient(args.pop("base_url"), args.pop("model"), **args)


def test_factory(fake_server):
    assert isinstance(make_task_parser("offline"), OfflineTaskParser)
    p = make_task_parser("openai", base_url=f"{fake_server.base}/good/v1", model="fm", timeout=1.0, retries=0)
    assert isinstance(p, OpenAITaskParser) and p.source == "openai:fm"
    with pytest.raises(InputError, match="back end"):
        make_task_parser("gpt")


def test_an_unknown_object_answer_is_read(fake_server):
    ans = _parser(fake_server, "unknown_object").parse("grasp the banana")
    assert (ans.category, ans.part, ans.prompt, ans.unknown_object) == (None, None, None, "banana")
    assert ans.source == "openai:fake-model"
    assert "unknown_object" in fake_server.requests[-1]["body"]["messages"][0]["content"]


@pytest.mark.parametrize("task, category", [("I want to peel a banana", None), ("grasp the banana", "knife")])
def test_a_model_may_not_grasp_another_object_for_an_unknown_one(fake_server, task, category):
    ans = _parser(fake_server, "peeling_knife").parse(task, category)
    assert (ans.category, ans.part, ans.prompt, ans.unknown_object) == (None, None, None, "banana")
    assert ans.source.startswith("offline (fallback: openai answered the 'knife' for the unknown object 'banana'")


def test_a_tool_for_an_unknown_thing_is_kept(fake_server):
    ans = _parser(fake_server, "peeling_knife").parse("cut the banana into slices")
    assert (ans.category, ans.part, ans.source) == ("knife", "handle", "openai:fake-model")
