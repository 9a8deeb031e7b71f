# The learned best: argmax of the progress a trained regressor predicts for each plan.
_target_: plugins.selectors.LearnedSelector
model: ${models.f1}            # a model file or an MLflow model URI
features: ${features}          # must be the feature set the model was trained on
tracking_uri: ${tracking.uri}  # where models:/ and runs:/ URIs are looked up
