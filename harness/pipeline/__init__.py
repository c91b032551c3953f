"""The nightly regression pipeline around `make nightly`.

* ``history``: one dated campaign folder per night and an append-only history
  index (one JSON line per night) that `harness history` and the report's
  regression chapter read;
* ``systemd``: the user service + timer pair that `make install-nightly` installs
  on a plain Linux box (the CI alternative is `.github/workflows/nightly.yml`).
"""
