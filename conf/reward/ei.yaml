# The Effectiveness Index, EI = I_a / (I_a + I_p) (paper eq. 1); a cost: learners minimise it.
name: ei
