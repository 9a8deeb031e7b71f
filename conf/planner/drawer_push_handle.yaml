# Pushes that close a drawer by its handle (plugins.push.PushPlanner): the pushing face centred on
# the handle's bar, which stands out of the front and so takes the push. Every parameter as in
# drawer_push.yaml (and door_push.yaml, documented there) but these.
defaults:
  - drawer_push
  - _self_
# Fractions of the front, on the generated 0.34 x 0.16 m front and drawer_close_handle.yaml's bar
# (0.11-0.23 m from the front's left edge, its centre 0.13 m above the bottom edge): the bar's middle half.
contact_distance: [0.4117647058823529, 0.5882352941176471]
contact_height: [0.78125, 0.84375]
