# The same scene as ball.json, in YAML.
inbetweener: 1
fps: 30
duration: 2.0
objects:
  - id: ball
    tracks:
      x:
        interpolation: natural
        extrapolation: constant
        keys: [{t: 0, v: 0}, {t: 1, v: 10}, {t: 2, v: 3}]
      y:
        keys:
          - t: 0
            v: 0
            interpolation: bezier
            handles:
              left: {type: auto-clamped}
              right: {type: free, dt: 0.3, dv: 2}
          - {t: 1, v: 5, ease: "cubic-bezier(0.42, 0, 0.58, 1)"}
          - {t: 2, v: 0}
      tint:
        space: oklch
        hue: shorter
        keys: [{t: 0, v: "#ff0000"}, {t: 2, v: "#0000ff"}]
