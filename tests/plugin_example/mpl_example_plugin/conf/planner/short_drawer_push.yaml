# mpl's drawer push, composed from this package: a slightly longer push past closed.
defaults:
  - drawer_push
push_past: 0.012
