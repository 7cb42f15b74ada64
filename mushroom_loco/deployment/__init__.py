"""Running trained policies outside the training stack, as a robot would: the policy as an ONNX file
(``onnx_policy``) and a second physics engine to check it in (``pybullet_go2``, ``sim_to_sim``)."""
