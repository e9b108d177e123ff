"""Co-simulation of the flapping-wing vehicle and its drive from the SSP package
`target/ssp/FlappingVehicle.ssp`: `ssp` reads it, `fmpy_master` runs it in fmpy,
`libcosim_run` and `ecos_run` in the two SSP hosts, `campaign` runs parameter studies on Dask."""
