"""The pipeline of a campaign, and the nightly regression around `make nightly`.

* ``driver``: `harness pipeline TIER`, the whole pipeline behind `make report`,
  `make nightly` and `make release` (run or submit, wait, verify, compare,
  post-process, record the night, report);
* ``history``: one dated campaign folder per night and an append-only history
  index (one JSON line per night) that `harness history` and the report's
  regression chapter read;
* ``systemd``: the user service + timer pair that `make install-nightly` installs
  on a plain Linux box (the CI alternative is `.github/workflows/nightly.yml`).
"""
