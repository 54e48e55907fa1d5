"""SimWorld episodes from Python: the verdict, determinism, the interpreter released
while Rust runs, bags readable by an independent reader."""

import threading

import numpy as np
import pytest

import pushing


def test_the_corridor_episode_succeeds_and_repeats_byte_for_byte(corridor_path):
    scenario = pushing.Scenario(corridor_path)
    a, b = scenario.run(), scenario.run()
    assert a.success and a.collisions == 0
    # Within ObjectAtTarget?'s default tolerance (docs/SETTINGS.md, target_tolerance).
    assert np.hypot(*(a.final_object[:2] - np.array(scenario.target))) <= 0.10
    assert a.log_jsonl() == b.log_jsonl()
    assert a.robot.shape == a.object.shape == (len(a.times), 3)
    assert a.records[0]["status"] in ("RUNNING", "Running")
    assert len(a.plans) >= 1
    other = scenario.with_seed(2).run()
    assert other.log_jsonl() != a.log_jsonl()


def test_an_episode_releases_the_interpreter(corridor_path):
    scenario = pushing.Scenario(corridor_path)
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        episode = scenario.run()
    finally:
        done.set()
        counter.join()
    assert episode.success
    # With the lock held for the whole episode the counter could not have run.
    assert ticks > 1000


def test_episodes_run_in_threads_give_the_sequential_results(corridor_path):
    scenarios = [pushing.Scenario(corridor_path).with_seed(s) for s in (1, 2)]
    sequential = [s.run().log_jsonl() for s in scenarios]
    results = [None, None]

    def run(i):
        results[i] = scenarios[i].run().log_jsonl()

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == sequential


def test_a_sim_world_driven_step_by_step_matches_run(corridor_path):
    scenario = pushing.Scenario(corridor_path)
    sim, coordinator = scenario.build()
    t, status = 0.0, None
    for k in range(5000):
        t = k * 0.1
        report = coordinator.step(t)
        if report.status is not None:
            status = report.status
        if coordinator.finished:
            break
        sim.advance(0.1)
    assert coordinator.finished == "SUCCESS" and status == "SUCCESS"
    assert coordinator.plan_version >= 1
    assert t == pytest.approx(scenario.run().time, abs=0.11)


def test_a_bad_scenario_is_a_typed_error(tmp_path):
    with pytest.raises(pushing.ConfigError):
        pushing.Scenario({"no_such_field": 1})
    with pytest.raises(pushing.PushingError):
        pushing.Scenario(tmp_path / "missing.json")
    with pytest.raises(pushing.PushingError):
        pushing.Scenario({"object": {"x": float("nan"), "y": 0.0, "theta": 0.0}})


def test_a_run_recorded_as_a_bag_opens_in_rosbags(corridor_path, tmp_path):
    rosbags = pytest.importorskip("rosbags.highlevel")
    episode = pushing.Scenario(corridor_path).run(bag=tmp_path / "bag")
    with rosbags.AnyReader([tmp_path / "bag"]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts["/tree/status"] == len(episode.times)
    assert counts["/plan"] == len(episode.plans)
    with pytest.raises(pushing.PushingError):
        pushing.Scenario(corridor_path).run(bag=tmp_path / "bag")  # not empty
