# Paper "noise" (Balch and Arkin): back away with uniform directional noise for a fixed time.
name: noise
duration_ms: 200   # how long to back away, milliseconds
spread_deg: 45     # noise half-width: heading + 180 deg + U(-spread, +spread), degrees in [0, 180]
