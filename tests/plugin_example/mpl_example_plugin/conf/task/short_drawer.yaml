# mpl's drawer task, composed from this package: a drawer open 0.20 m instead of 0.28 m.
defaults:
  - drawer_close
initial_opening: 0.20
