"""Walls: conditions per mkbound (`conditions`), their normals and the check (`normals`), mDBC
ghost nodes (`ghosts`), the no-penetration pair term (`no_penetration`), the wall model the
stepper runs (`walls`), and the normals report of `sphcore normals` (`report`)."""
