# What accuracy costs: the Martin & Moyce dam break from rest at four dp (direct runs only),
# front error against the experiment vs wall time.
threads: 2
vtk: false
studies:
  dambreak_convergence:
    scene: config/scenes/dambreak_2d.yaml
    chain: false
    coarse: {dp: 0.1, tmax: 0.1}
    fine: {dp: [0.08, 0.05, 0.04, 0.025], direct_tmax: 0.75}
    set: ["time.output_interval=0.005"]
    reference: {kind: martin_moyce_front}
