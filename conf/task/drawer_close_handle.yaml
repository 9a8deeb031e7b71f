# The drawer-closing task with a handle on the drawer's front (plugins.drawer.DrawerCloseTask): the
# drawer-opening task's bar, so that a push may take the front or the handle (skill=drawer_close_modes).
# Every parameter as in drawer_close.yaml (documented there) but these.
defaults:
  - drawer_close
  - _self_
geometry:
  handle:                    # a bar across the front's middle, on a post at each end (plugins.cabinet.Handle)
    length: 0.12             # m
    thickness: 0.012         # its square section (m)
    standout: 0.05           # its outer side from the front (m)
    below_top: 0.03          # its centre under the front's top edge (m)
