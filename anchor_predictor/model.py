"""Public Python API of the anchor penetration model (pure library, no ROS).

    from anchor_predictor.model import load_parameters, predict
    params = load_parameters("config/params.yaml")
    result = predict(params, impact_speed=20.0)
    result.final_depth, result.time_to_rest, result.max_speed   # m, s, m/s
    result.time, result.depth, result.speed                     # profile arrays

    predict(params, drop_height=30.0)              # released at rest 30 m above the mudline
    predict(params, drop_height=12.0, speed=18.0)  # a measured state during the fall
    predict(params, tip_depth=5.0, speed=21.0)     # a measured state in the soil

The model is Sharma (2019), J. Fluid Mech. Rapids, read as docs/model.md
fixes it; see the modules shape, flow, clay, resistance (the physics), motion (the ODE
solver), water (the free fall) and prediction (the driver).
"""

from anchor_predictor.physics.parameters import (SCHEMA, ParameterError, Parameters, load_parameters,
                         make_parameters)
from anchor_predictor.physics.prediction import Prediction, PredictionError, Predictor, Profile, predict

__all__ = ["SCHEMA", "ParameterError", "Parameters", "Prediction", "PredictionError",
           "Predictor", "Profile", "load_parameters", "make_parameters", "predict"]
