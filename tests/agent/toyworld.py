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


@dataclass
class ToyICub:
    """Gaze-coordinate reaches; objects at (x, y) with a reachable flag (§5.3.2 depth)."""

    spots: list[tuple[float, float]]
    objects: dict[int, tuple[float, float]] = field(default_factory=dict)
    colours: dict[int, str] = field(default_factory=dict)
    unreachable: set[tuple[float, float]] = field(default_factory=set)
    depth: bool = True
    hand_at: tuple[float, float] = (0.0, 0.0)
    holding: int | None = None
    touching_hand: bool = False
    fetch_to: list[tuple[float, float]] = field(default_factory=list)
    fetches: int = 0
    interfere: tuple[int, tuple[float, float]] | None = None  # move during the next reach
    words: list[str] = field(default_factory=list)

    def repertoire(self) -> list[Action]:
        return [reach(x, y) for x, y in self.spots] + [
            Action.of("press"), Action.of("grasp"), Action.of("release")
        ]

    def execute(self, action: Action) -> None:
        self.touching_hand = False
        if action.name == "reach":
            p = dict(action.params)
            self.hand_at = (p["x"], p["y"])
            if self.interfere is not None:
                oid, to = self.interfere
                self.objects[oid] = to
                self.interfere = None
            if self.holding is not None:
                self.objects[self.holding] = self.hand_at
            for oid, pos in list(self.objects.items()):
                if pos == self.hand_at and pos in self.unreachable and self.fetch_to:
                    self.objects[oid] = self.fetch_to[self.fetches % len(self.fetch_to)]
                    self.fetches += 1
        elif action.name == "grasp":
            t = self._touched()
            if t is None:
                self.touching_hand = True
            else:
                self.holding = t
        elif action.name == "release":
            self.holding = None

    def _touched(self) -> int | None:
        for oid, pos in self.objects.items():
            if pos == self.hand_at and pos not in self.unreachable:
                return oid
        return None

    def perceive(self) -> WorldState:
        obs = [hand(*self.hand_at)]
        for oid, (x, y) in self.objects.items():
            r = (x, y) not in self.unreachable if self.depth else None
            obs.append(iobj(oid, x, y, self.colours.get(oid, "red"), r))
        t = self._touched()
        if self.holding is not None:
            obs.append(Observation("holding", id=self.holding))
        elif t is not None:
            obs.append(Observation("touch", id=t))
        if self.touching_hand:  # felt once as the empty grasp closes, like the MuJoCo iCub
            obs.append(Observation("touch", id="hand"))
            self.touching_hand = False
        obs += [word(w) for w in self.words]
        return WorldState(obs)


def run_goal(agent: Agent, toy, goal, max_steps: int = 8):
    """Execute a goal on a toy world with re-planning (§5.7–5.8); returns (GoalRun, instances)."""
    from pschema.agent.controller import GoalRun

    gr = GoalRun(agent, tuple(goal))
    done = []
    for _ in range(max_steps):
        before = toy.perceive()
        inst = gr.next_step(before)
        if inst is None:
            break
        res = agent.resolve(inst, before)
        assert res.ok, f"cannot resolve {inst}"
        for st in res.steps:
            toy.execute(st.action)
        after = toy.perceive()
        agent.memory.learn(before, after, inst, res.steps[-1].action)
        gr.advance(inst)
        done.append(inst)
    gr.finish(toy.perceive())
    return gr, done
