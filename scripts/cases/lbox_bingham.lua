-- A small 3D L-box with a Bingham fluid (bi-viscosity), the gate lifted over 2.5 s, no rebars.
local scc = require "scc"
local lbox = require "scc.lbox"

local spacing = scc.param("spacing", 0.02)
local scene, info = lbox.build({ name = "bingham", density = 2300, model = "bingham",
                                 yield_stress = scc.param("yield_stress", 50),
                                 plastic_viscosity = scc.param("viscosity", 50),
                                 preyield_viscosity = scc.param("preyield_viscosity", 5e4) },
                               { spacing = spacing, rebars = false, scene = { dt_max = 2e-3 } })
local result = scene:run{ t_end = scc.param("t_end", 8), stop = "rest", rest_energy = 1e-6, rest_min_time = 3,
                          output = scc.output_dir("lbox_bingham.h5"), every = 0.25, case_name = "lbox_bingham" }
local h = lbox.heights(scene, info)
print(string.format("t = %.2f s (%s), %d steps, wall %.1f s; heights [mm] %s", result.time, result.stop_reason,
                    result.steps, result.wall_time, lbox.heights_text(h)))
