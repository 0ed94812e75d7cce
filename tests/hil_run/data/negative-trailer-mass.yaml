name: negative-trailer-mass
plant:
  model: dynamic
  dynamics: {trailer_mass_kg: -400}
