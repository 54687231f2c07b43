"""freeze_startup_objects / FullCollectionTimer: the GC settings every node applies after start-up."""
import gc

from simlauncher.realtime import FullCollectionTimer, freeze_startup_objects


def test_timer_counts_full_collections_and_ignores_young_ones():
    pauses = []
    timer = FullCollectionTimer(on_pause_ms=pauses.append)
    gc.callbacks.append(timer)
    try:
        gc.collect(0)
        gc.collect(1)
        assert timer.count == 0
        gc.collect()
        gc.collect()
    finally:
        gc.callbacks.remove(timer)
    assert timer.count == 2 and len(pauses) == 2
    assert timer.max_ms == max(pauses) >= 0.0
    assert dict(timer.as_key_values())["gc_full_count"] == "2"


def test_freeze_takes_start_up_objects_out_of_full_collections():
    survivors = [[i] for i in range(20000)]  # long-lived objects, as start-up leaves them
    timer = freeze_startup_objects()
    try:
        assert gc.get_freeze_count() >= len(survivors)
        assert timer in gc.callbacks
        gc.collect()
        assert timer.count == 1
    finally:
        gc.callbacks.remove(timer)
        gc.unfreeze()
