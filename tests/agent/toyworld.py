"""Hand-fed worlds for agent tests: observation builders and a tiny symbolic Adept and iCub.

These are test fixtures, not robots: they produce the observation vocabulary the MuJoCo
embodiments produce (docs/BODY.md) from a few lines of bookkeeping, so the schema mechanism
can be tested against the thesis figures without a simulator.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pschema.agent import Action, Observation, WorldState
from pschema.agent.controller import Agent
from pschema.agent.memory import MemoryConfig, SchemaMemory

TOUCH = Observation("touch")


def finger(f: int) -> Observation:
    return Observation("visual", id="finger", colour="green", field=f)


def obj(i: int, f: int, colour: str = "blue") -> Observation:
    return Observation("visual", id=i, colour=colour, field=f)


def hand(x: float, y: float) -> Observation:
    return Observation("visual", id="hand", colour="yellow", x=x, y=y)


def iobj(i: int, x: float, y: float, colour: str = "red", reachable: bool | None = None):
    props = dict(id=i, colour=colour, x=x, y=y)
    if reachable is not None:
        props["reachable"] = reachable
    return Observation("visual", props)


def word(w: str) -> Observation:
    return Observation("word", word=w)


def move(i: int) -> Action:
    return Action.of("move", j1=round(0.1 * i, 2), j2=round(0.05 * i, 2))


def reach(x: float, y: float) -> Action:
    return Action.of("reach", x=x, y=y)


@dataclass
class ToyAdept:
    """Configurations ``0..n-1``; configuration i puts the finger in field ``fields[i]``.

    Fields in ``far`` are pointing fields: the finger is raised there and never touches.
    """

    fields: list[int]
    far: set[int] = field(default_factory=set)
    objects: dict[int, int] = field(default_factory=dict)  # object id -> field
    colours: dict[int, str] = field(default_factory=dict)
    finger_field: int = 0
    fetch_to: list[int] = field(default_factory=list)  # caregiver's fetch places, in order
    fetches: int = 0
    words: list[str] = field(default_factory=list)

    def repertoire(self) -> list[Action]:
        return [move(i) for i in range(len(self.fields))]

    def execute(self, action: Action) -> None:
        i = [a for a in self.repertoire()].index(action)
        self.finger_field = self.fields[i]
        if self.finger_field in self.far:
            for oid, f in list(self.objects.items()):
                if f == self.finger_field and self.fetch_to:
                    self.objects[oid] = self.fetch_to[self.fetches % len(self.fetch_to)]
                    self.fetches += 1

    def perceive(self) -> WorldState:
        obs = [finger(self.finger_field)]
        for oid, f in self.objects.items():
            obs.append(obj(oid, f, self.colours.get(oid, "blue")))
            if f == self.finger_field and f not in self.far:
                obs.append(TOUCH)
        obs += [word(w) for w in self.words]
        return WorldState(obs)


def play_step(agent: Agent, world_obj, actions=None):
    """One play step on a toy world: decide, resolve, execute, learn. Returns the decision."""
    before = world_obj.perceive()
    d = agent.decide(before, world_obj.repertoire(), actions)
    if d.instance is None:
        world_obj.execute(d.primitive)
        after = world_obj.perceive()
        events = agent.memory.learn(before, after, None, d.primitive)
        return d, events
    res = agent.resolve(d.instance, before)
    assert res.ok, f"could not resolve {d.instance}"
    for st in res.steps:
        world_obj.execute(st.action)
    after = world_obj.perceive()
    events = agent.memory.learn(before, after, d.instance, res.steps[-1].action)
    return d, events


def new_agent(**cfg) -> Agent:
    return Agent(SchemaMemory(config=MemoryConfig(**cfg)))
