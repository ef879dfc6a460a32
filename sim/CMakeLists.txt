# libmrqp_sim: simulator interface, Bullet and ODE backends, OSMesa renderer (later issues).
