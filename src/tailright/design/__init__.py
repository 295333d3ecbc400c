"""Design tools built on the physics: actuator selection (:mod:`tailright.design.motor_size`)."""
