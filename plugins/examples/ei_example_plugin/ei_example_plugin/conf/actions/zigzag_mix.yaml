# Example action set mixing the plugin's method with built-ins: learn whether zigzag beats repel.
name: zigzag_mix
methods:
  - {name: original}
  - {name: repel, duration_ms: 200}
  - {name: zigzag, duration_ms: 200}
  - {name: zigzag, duration_ms: 200, alternate: false}
