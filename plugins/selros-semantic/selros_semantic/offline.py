"""The offline reasoner: an LLMBackend that answers from the structured facts with explicit rules.

It is not a language model. It reads ``request.query`` (the facts behind the
prompt), applies the commonsense knowledge of ``knowledge/*.yaml`` through the
functions of :mod:`selros_semantic.reasoner`, and replies with JSON text in the
requested schema, so the labeler treats it like any other backend.
"""

from __future__ import annotations

import json
from dataclasses import fields
from typing import ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field

from selros_core import ROOM_TYPES, Completion, CompletionRequest, LLMBackend, Query, SelrosError

from .answers import EnvironmentAnswer, RoomGuess, RoomLabel
from .joins import load_join_model
from .knowledge import load_knowledge
from .prompts import room_name
from .reasoner import Evidence, ReasonerSettings, Room, group_rooms, room_labels, room_level_type, segment_evidence

NAME = "offline-reasoner"
DEFAULTS = ReasonerSettings()


class OfflineReasoner(LLMBackend):
    """Rule-based commonsense reasoner over the query's facts (no network, no model weights)."""

    supports_schema: ClassVar[bool] = True

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        objects_knowledge: str = Field("", description="path of an object-evidence YAML file replacing the "
                                                       "packaged knowledge/objects.yaml")
        rooms_knowledge: str = Field("", description="path of a room-priors YAML file replacing the packaged "
                                                     "knowledge/rooms.yaml")
        evidence_scale: float = Field(DEFAULTS.evidence_scale, gt=0, description="log-odds per unit of object evidence weight")
        discount_from_share: float = Field(DEFAULTS.discount_from_share, ge=0, le=1, description="objects seen from more than this share "
                                           "of a home's segments count less, down to nothing when seen from all")
        fragment_penalty: float = Field(DEFAULTS.fragment_penalty, ge=0, description="log-odds against a room far smaller than the "
                                        "minimum room area (it is more likely part of a neighbour)")
        shared_with_neighbour: float = Field(DEFAULTS.shared_with_neighbour, ge=0, le=1, description="weight factor of an object that "
                                             "a neighbouring segment saw too (it may belong to either)")
        false_label_share: float = Field(DEFAULTS.false_label_share, ge=0, lt=1, description="chance that a label reported "
                                         "once (in one view, by no neighbouring segment) is a false detection: such a "
                                         "label makes no type more than 1/share times likelier than another (0: every "
                                         "label is trusted)")
        chance_evidence: float = Field(DEFAULTS.chance_evidence, ge=0, description="share of the mean evidence of the "
                                       "knowledge's entries (what a label drawn at random gives each type) taken off "
                                       "every label reported once")
        seen_elsewhere_weight: float = Field(
            DEFAULTS.seen_elsewhere_weight, ge=0, le=1, description="weight factor of an object seen from a "
            "segment's viewpoint but standing in another segment (located detections): a piece of a room sees the "
            "rest of the room, and also, less usefully, the next room through a door")
        area_scale_power: float = Field(
            DEFAULTS.area_scale_power, ge=0, description="typical and minimum room areas scale with (mapped home area "
            "/ expected home area) to this power (0: the areas as written; 1: in proportion)")
        own_labels_per_room: float = Field(
            DEFAULTS.own_labels_per_room, ge=0, description="labels with evidence that a room's own objects give; a "
            "list given without view counts holding n such labels is taken to be false in a share 1 - k/n of them "
            "(doubted and measured against a random label's evidence; 0: every label of a given list is trusted)")
        guess_weight: float = Field(DEFAULTS.guess_weight, ge=0, description="log-odds bonus, per segment, for keeping the "
                                    "room-level first guess at the environment level")
        joins: Literal["border", "model"] = Field(
            DEFAULTS.joins, description="log-odds of joining two neighbouring segments into one room: by the kind of "
            "their border (knowledge/rooms.yaml boundary_log_odds), or from the learned pairwise model "
            "(knowledge/joins.json: border, sizes, object lists, type agreement)")
        join_weight: float = Field(DEFAULTS.join_weight, ge=0, description="factor on the model's log-odds "
                                   "(joins: model)")
        join_model: str = Field(DEFAULTS.join_model, description="path of a join model JSON written by python -m "
                                "selros_semantic.fit_joins replacing the packaged knowledge/joins.json")

    def __init__(self, params: BaseModel | None = None) -> None:
        super().__init__(params)
        p = self.params
        self.knowledge = load_knowledge(p.objects_knowledge, p.rooms_knowledge)
        self.settings = ReasonerSettings(**p.model_dump(include={f.name for f in fields(ReasonerSettings)}))
        if p.joins == "model":
            load_join_model(p.join_model)  # a bad model file is an error now, not at the first query

    def complete(self, request: CompletionRequest) -> Completion:
        query = request.query
        if query is None:
            raise SelrosError("the offline reasoner answers only requests that carry a structured query "
                              "(CompletionRequest.query), as the hierarchical labeler sends; this request has none")
        unknown = set(query.room_types) - set(ROOM_TYPES)
        if unknown:
            raise SelrosError(f"the offline reasoner knows the room types {', '.join(ROOM_TYPES)}; "
                              f"the query asks for {', '.join(sorted(unknown))}")
        if not query.segments:
            raise SelrosError("the query has no segments to label")
        if query.level == "room":
            answer: BaseModel = self._room_level(query)
        else:
            answer = self._environment_level(query)
        return Completion(text=json.dumps(answer.model_dump(), ensure_ascii=False), model=NAME)

    def _room_level(self, query: Query) -> RoomGuess:
        segment = query.segments[0]
        room_type, support = room_level_type(segment, self.knowledge, self.settings,
                                             use_area=query.mode != "obj_info")
        return RoomGuess(room=segment.info.id, room_type=room_type, reason=_support_text(support, room_type))

    def _environment_level(self, query: Query) -> EnvironmentAnswer:
        if query.mode == "obj_info":
            return self._objects_only(query)
        guesses = query.guesses if query.mode == "selros" else {}
        rooms, evidence = group_rooms(query.segments, self.knowledge, self.settings, guesses)
        labels = room_labels(rooms)
        room_of = {seg: room for room in rooms for seg in room.segments}
        return EnvironmentAnswer(rooms=[
            RoomLabel(room=s.info.id, label=labels[s.info.id], reason=_room_reason(room_of[s.info.id], s.info.id,
                                                                                  evidence))
            for s in query.segments])

    def _objects_only(self, query: Query) -> EnvironmentAnswer:
        """Objects only: each segment's type from its (home-wide discounted) objects, each its own room."""
        evidence = segment_evidence(query.segments, self.knowledge, self.settings)
        rooms = [Room((s.info.id,), ROOM_TYPES[int(evidence.log_q[s.info.id].argmax())])
                 for s in query.segments]
        labels = room_labels(rooms)
        return EnvironmentAnswer(rooms=[
            RoomLabel(room=segment.info.id, label=labels[segment.info.id],
                      reason=_support_text(evidence.support[segment.info.id], room.room_type))
            for segment, room in zip(query.segments, rooms)])


def _support_text(support: list[tuple[str, str, float]], room_type: str) -> str:
    names = [name for name, kind, _ in support if kind == room_type][:4]
    if names:
        return f"objects pointing to {room_type}: {', '.join(names)}"
    return f"no object points clearly to a room type; {room_type} is the most likely from the other facts"


def _room_reason(room: Room, segment_id: int, evidence: Evidence) -> str:
    text = _support_text([r for seg in room.segments for r in evidence.support[seg]], room.room_type)
    others = [room_name(seg) for seg in room.segments if seg != segment_id]
    if others:
        text += f"; one room together with {', '.join(others)}"
    return text
