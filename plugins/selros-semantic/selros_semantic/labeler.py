"""The hierarchical query (paper, Section IV.C) and its single-query ablations, as a SemanticLabeler."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from selros_core import (
    ROOM_TYPES,
    Completion,
    CompletionRequest,
    LLMBackend,
    Message,
    Query,
    SegmentFacts,
    SemanticInfo,
    SemanticLabeler,
    Transcript,
    TranscriptEntry,
)

from .answers import EnvironmentAnswer, RoomGuess, parse_environment_answer, parse_room_answer, response_schema, split_label
from .knowledge import load_knowledge
from .prompts import LabelSpread, PromptSet, room_name
from .reasoner import ReasonerSettings, room_level_type

Mode = Literal["selros", "obj_info", "obj_room_info"]
STAGE_ROOM, STAGE_ENVIRONMENT, STAGE_SINGLE = "room-level", "environment-level", "single-query"


class LabelCheck(BaseModel):
    """What could be read from an environment-level answer, and what is wrong with it."""

    labels: dict[int, tuple[str, int | None]] = Field(default_factory=dict)
    problems: list[str] = Field(default_factory=list, description="need a new answer (missing, unknown type, conflict)")
    repairs: list[str] = Field(default_factory=list, description="fixed without asking again")
    conflicts: list[str] = Field(default_factory=list, description="segments labelled twice differently (also problems)")


def check_labels(pairs: list[tuple[int, str]], segment_ids: list[int]) -> LabelCheck:
    """Validate (segment id, label) pairs: every segment exactly once, known ids, known types."""
    known = set(segment_ids)
    check = LabelCheck()
    unknown_ids = sorted({seg for seg, _ in pairs if seg not in known})
    if unknown_ids:
        check.repairs.append("ignored labels for segments that do not exist: "
                             + ", ".join(room_name(i) for i in unknown_ids))
    for seg, label in pairs:
        if seg not in known:
            continue
        room_type, number = split_label(label)
        if room_type not in ROOM_TYPES:
            check.problems.append(f"{room_name(seg)} is labelled {label!r}, but the type must be one of "
                                  f"{', '.join(ROOM_TYPES)}")
            continue
        if seg in check.labels:
            if check.labels[seg] != (room_type, number):
                conflict = f"{room_name(seg)} is labelled more than once with different labels"
                check.problems.append(conflict)
                check.conflicts.append(conflict)
            continue
        check.labels[seg] = (room_type, number)
    missing = [i for i in segment_ids if i not in check.labels]
    unlabelled_types = {seg for seg in missing if any(p.startswith(room_name(seg) + " is labelled") for p in check.problems)}
    absent = [i for i in missing if i not in unlabelled_types]
    if absent:
        check.problems.append("no label for " + ", ".join(room_name(i) for i in absent))
    return check


class HierarchicalLabeler(SemanticLabeler):
    """Room-level queries, then one environment-level query (``selros``), or one single query (ablations)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        mode: Mode = Field("selros", description="selros: hierarchical query; obj_info: objects only, one query; "
                                                 "obj_room_info: objects and room facts, one query")
        prompt_version: str = Field("v1", description="folder of prompt templates in selros_semantic/prompts")
        max_retries: int = Field(2, ge=0, le=10, description="re-asks of a failed or unusable answer, per query")

    def label(self, segments: list[SegmentFacts], backend: LLMBackend, transcript: Transcript) -> SemanticInfo:
        segments = sorted(segments, key=lambda s: s.info.id)
        if not segments:
            return SemanticInfo(labels={})
        prompts = PromptSet(self.params.prompt_version)
        structured = bool(getattr(backend, "supports_schema", False))
        warnings: list[str] = []
        guesses: dict[int, str] = {}
        if self.params.mode == "selros":
            guesses = self._room_level(segments, backend, transcript, prompts, structured, warnings)
        request = self._environment_request(segments, guesses, prompts, structured)
        stage = STAGE_ENVIRONMENT if self.params.mode == "selros" else STAGE_SINGLE
        check = self._ask_environment(request, segments, backend, transcript, prompts, structured, stage)
        warnings += [f"{stage} answer repaired: {r}" for r in check.repairs]
        warnings += [f"{stage} answer kept the first label given: {c}" for c in check.conflicts]
        labels = self._final_labels(segments, check, guesses, warnings, stage)
        fallback = [s.info.id for s in segments if s.info.id not in check.labels and s.info.id not in guesses]
        return SemanticInfo(labels=labels, first_guess=guesses, warnings=warnings, fallback=fallback)

    # --- room level -----------------------------------------------------------------
    def _room_request(self, segment: SegmentFacts, prompts: PromptSet, structured: bool,
                      spread: LabelSpread | None = None) -> CompletionRequest:
        schema = response_schema(RoomGuess)
        text = prompts.fill("room_query", facts=prompts.segment(segment, with_room_info=True, spread=spread),
                            room_name=room_name(segment.info.id), room_types=", ".join(ROOM_TYPES),
                            answer_format=prompts.answer_format("room", structured, schema, [segment.info.id]))
        return CompletionRequest(
            messages=[Message(role="system", content=prompts.role()), Message(role="user", content=text)],
            response_schema=schema, schema_name="room_guess",
            query=Query(level="room", mode=self.params.mode, segments=[segment], room_types=list(ROOM_TYPES)))

    def _room_level(self, segments: list[SegmentFacts], backend: LLMBackend, transcript: Transcript,
                    prompts: PromptSet, structured: bool, warnings: list[str]) -> dict[int, str]:
        spread = LabelSpread.of(segments)
        pending = {s.info.id: self._room_request(s, prompts, structured, spread) for s in segments}
        guesses: dict[int, str] = {}
        failures: dict[int, str] = {}
        for attempt in range(1, self.params.max_retries + 2):
            ids = sorted(pending)
            results = _complete_many(backend, [pending[i] for i in ids])
            for seg, result in zip(ids, results):
                request = pending[seg]
                if isinstance(result, Exception):
                    failures[seg] = _describe(result)
                    transcript.add(TranscriptEntry(stage=STAGE_ROOM, attempt=attempt, request=request,
                                                   error=failures[seg]))
                    continue
                transcript.add(TranscriptEntry(stage=STAGE_ROOM, attempt=attempt, request=request, completion=result))
                room_type = parse_room_answer(prompts.answer_section(result.text), seg)
                if room_type in ROOM_TYPES:
                    guesses[seg] = room_type
                    del pending[seg]
                    continue
                problem = (f"the type must be one of {', '.join(ROOM_TYPES)}, got {room_type!r}" if room_type
                           else "no room type could be read from it")
                failures[seg] = problem
                pending[seg] = _follow_up(request, result.text, prompts.fill(
                    "reask_room", problems=problem, room_types=", ".join(ROOM_TYPES), room_name=room_name(seg),
                    answer_format=prompts.answer_format("room", structured, request.response_schema or {}, [seg])))
            if not pending:
                break
        for seg in sorted(pending):
            warnings.append(f"{STAGE_ROOM} query for {room_name(seg)} gave no usable answer "
                            f"({failures.get(seg, 'unknown failure')}); it has no first guess")
        return guesses

    # --- environment level / single query --------------------------------------------
    def _environment_request(self, segments: list[SegmentFacts], guesses: dict[int, str], prompts: PromptSet,
                             structured: bool) -> CompletionRequest:
        mode = self.params.mode
        ids = [s.info.id for s in segments]
        schema = response_schema(EnvironmentAnswer)
        spread = LabelSpread.of(segments)
        facts = "\n".join(prompts.segment(s, with_room_info=mode != "obj_info", guess=guesses.get(s.info.id),
                                          show_guess=mode == "selros", spread=spread) for s in segments)
        total_area = sum(s.info.area_m2 for s in segments)
        text = prompts.fill("environment_query" if mode == "selros" else "single_query", count=len(segments),
                            total_area_m2=f"{total_area:.1f}",
                            facts=facts, room_types=", ".join(ROOM_TYPES), **prompts.examples(ids),
                            answer_format=prompts.answer_format("environment", structured, schema, ids))
        return CompletionRequest(
            messages=[Message(role="system", content=prompts.role()), Message(role="user", content=text)],
            response_schema=schema, schema_name="semantic_information",
            query=Query(level="environment", mode=mode, segments=segments, guesses=guesses,
                        room_types=list(ROOM_TYPES)))

    def _ask_environment(self, request: CompletionRequest, segments: list[SegmentFacts], backend: LLMBackend,
                         transcript: Transcript, prompts: PromptSet, structured: bool, stage: str) -> LabelCheck:
        ids = [s.info.id for s in segments]
        best = LabelCheck(problems=["the backend gave no answer"])
        for attempt in range(1, self.params.max_retries + 2):
            try:
                completion = _checked_answer(backend.complete(request))
                if isinstance(completion, Exception):
                    raise completion
            except Exception as error:  # an HTTP error or timeout must not end the run
                transcript.add(TranscriptEntry(stage=stage, attempt=attempt, request=request, error=_describe(error)))
                best.problems = [f"the backend failed: {_describe(error)}"] if not best.labels else best.problems
                continue
            transcript.add(TranscriptEntry(stage=stage, attempt=attempt, request=request, completion=completion))
            check = check_labels(parse_environment_answer(prompts.answer_section(completion.text)), ids)
            if len(check.labels) >= len(best.labels) or not best.labels:
                best = check
            if not check.problems:
                return check
            request = _follow_up(request, completion.text, prompts.fill(
                "reask", problems="; ".join(check.problems + check.repairs), count=len(ids),
                room_list=", ".join(room_name(i) for i in ids), room_types=", ".join(ROOM_TYPES),
                answer_format=prompts.answer_format("environment", structured, request.response_schema or {}, ids)))
        return best

    def _final_labels(self, segments: list[SegmentFacts], check: LabelCheck, guesses: dict[int, str],
                      warnings: list[str], stage: str) -> dict[int, str]:
        """Labels from the checked answer; a segment it leaves out gets its room-level guess, or failing that the
        type its facts support best."""
        numbers_used: dict[str, set[int]] = {t: set() for t in ROOM_TYPES}
        for room_type, number in check.labels.values():
            if number is not None:
                numbers_used[room_type].add(number)

        def fresh(room_type: str) -> int:
            number = max(numbers_used[room_type], default=0) + 1
            numbers_used[room_type].add(number)
            return number

        labels: dict[int, str] = {}
        knowledge = None
        for segment in segments:
            seg = segment.info.id
            if seg in check.labels:
                room_type, number = check.labels[seg]
                if number is None:
                    number = fresh(room_type)
                    warnings.append(f"{stage} answer gave {room_name(seg)} no room number; "
                                    f"it becomes {room_type}{number} (a room of its own)")
                labels[seg] = f"{room_type}{number}"
                continue
            if seg in guesses:
                room_type, source = guesses[seg], "its room-level guess"
            else:
                knowledge = knowledge or load_knowledge()
                room_type, _ = room_level_type(segment, knowledge, ReasonerSettings(),
                                               use_area=self.params.mode != "obj_info")
                source = "the type its facts support best (offline knowledge)"
            labels[seg] = f"{room_type}{fresh(room_type)}"
            reason = "; ".join(check.problems) or "no label"
            warnings.append(f"{room_name(seg)} was not labelled by the {stage} query ({reason}); "
                            f"fallback {labels[seg]} from {source}")
        return labels


def _complete_many(backend: LLMBackend, requests: list[CompletionRequest]) -> list[Completion | Exception]:
    try:
        results = backend.complete_many(requests)
    except Exception as error:  # a backend whose batch call fails as a whole
        return [error] * len(requests)
    if not isinstance(results, (list, tuple)):
        return [TypeError(f"the backend's complete_many returned {type(results).__name__}, not a list of "
                          "one answer per request")] * len(requests)
    if len(results) != len(requests):
        return [RuntimeError(f"the backend returned {len(results)} answers for {len(requests)} requests")] \
            * len(requests)
    return [_checked_answer(result) for result in results]


def _checked_answer(result: object) -> Completion | Exception:
    """A backend's answer, or the error it counts as when it is not a :class:`Completion`."""
    if isinstance(result, (Completion, Exception)):
        return result
    return TypeError(f"the backend returned {type(result).__name__}, not a selros_core.Completion")


def _follow_up(request: CompletionRequest, answer: str, message: str) -> CompletionRequest:
    """The same conversation with the unusable answer and a request to answer again."""
    return request.model_copy(update={"messages": [*request.messages, Message(role="assistant", content=answer),
                                                   Message(role="user", content=message)]})


def _describe(error: Exception) -> str:
    return f"{type(error).__name__}: {error}"
