"""Stepping releases the GIL: other Python threads run during World.run, and
a call on a world that another thread is stepping fails cleanly."""

import threading
import time

import ooze


def test_a_python_thread_keeps_running_during_run():
    world = ooze.World(ooze.load_scene("dam_break"), threads=1)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.perf_counter()
    world.run(1.0)
    end = time.perf_counter()
    stop.set()
    counter.join()
    during = [t for t in ticks if start <= t <= end]
    # Held GIL: the counter would stall for the whole run. Released: it ticks
    # about every millisecond, so at least a quarter of that rate.
    assert end - start > 0.05
    assert len(during) > 0.25 * (end - start) / 0.001


def test_a_call_while_another_thread_steps_raises_not_races():
    world = ooze.World(ooze.load_scene("dam_break"), threads=1)
    runner = threading.Thread(target=world.run, args=(1.0,))
    busy = served = 0
    runner.start()
    while runner.is_alive():
        try:
            world.positions
            served += 1
        except RuntimeError as e:
            assert "another thread" in str(e)
            busy += 1
        time.sleep(0.0005)
    runner.join()
    assert busy > 0  # the stepping thread held the world most of the time
    assert abs(world.time - 1.0) < 1 / 120
