"""Rule track: the mission as a CSV (wearlib.track.reference_track or Track.from_csv)."""

from _wf import run


def main(sm, log):
    from wearlib.track import Track, reference_track

    source = sm.params.track["source"]
    if source == "reference":
        track = reference_track()
        log.info("the paper's reference track")
    else:
        track = Track.from_csv(source)
        log.info("track read from %s", source)
    log.info("length %.1f m, running time %.1f s", track.length, track.duration)
    track.to_csv(sm.output.track)


run(snakemake, main)  # noqa: F821 (injected by Snakemake)
