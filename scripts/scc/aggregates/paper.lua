-- The two coarse aggregates of the reference paper (Table 1, Table 2) as fit targets, and the
-- paper's own particle counts (Tables 5 and 6) for comparison only: the fit never reads them.
--
-- The paper's Fig. 7 (grading curves) is not available, so the 5-10, 10-20 and over 20 mm
-- fractions are derived (docs/aggregates.md, "Targets"): with every CA retained on 5 mm, the FM
-- of Table 1 fixes f_mid + 2 f_large = FM - 6 (crushed stone 0.68, LCA 0.44). For the crushed
-- stone the share above 15 mm (25.6 %, section 4.3.2) on a log-linear grading curve between the
-- sieves asks for f_large < 0, so f_large = 0 (the closest admissible value); for the LCA nothing
-- more is given and f_large = 0 is taken too (its FM is lower). Both may be overridden.
local M = {}

M.crushed_stone = {
  name = "crushed stone",
  density = 2720,            -- kg/m^3, surface-dry (Table 1), the CA particles' density (Table 5)
  fineness_modulus = 6.68,   -- Table 1
  shape_index = 0.52,        -- Table 1 (permeability test)
  volume_fraction = 0.342,   -- Table 2: V_CA 34.2 %
  fractions = { 0.32, 0.68, 0.0 },  -- 5-10, 10-20, over 20 mm (derived, see above)
  shapes = { "LO", "TR", "LA", "CO", "PR", "IR" },  -- Table 6: all six occur
}

M.lca = {
  name = "lightweight CA (expanded clay)",
  density = 1680,
  fineness_modulus = 6.44,
  shape_index = 0.88,
  volume_fraction = 0.342,
  fractions = { 0.56, 0.44, 0.0 },
  shapes = { "LO", "LA", "PR" },  -- Table 6: only these occur for the LCA
}

-- Tables 5 and 6 (24 L of concrete, 10 mm particles).
M.table5 = {
  [1] = { si_dpmp = { ca = 2142, eps = 8188, mortar = 15812 }, dpmp = { ca = 3221, eps = 8011, mortar = 15989 } },
  [2] = { si_dpmp = { ca = 2175, eps = 8193, mortar = 15807 }, dpmp = { ca = 3221, eps = 8029, mortar = 15971 } },
}
M.table6 = {
  [1] = { LO = 410, TR = 602, LA = 308, CO = 288, PR = 438, IR = 96 },
  [2] = { LO = 903, TR = 0, LA = 615, CO = 0, PR = 657, IR = 0 },
}
-- Table 8: measured CA volume fraction (%) of concrete No. 1 after the L-flow, mean of 3 tests,
-- zones A-D: total, upper and lower layer.
M.table8 = {
  total = { 33.9, 35.5, 34.1, 32.3 },
  upper = { 32.3, 32.2, 31.6, 31.3 },
  lower = { 35.3, 39.0, 36.7, 33.3 },
}
M.table9 = { [1] = { si_dpmp = 1.5, dpmp = 1.9 }, [2] = { si_dpmp = 1.1, dpmp = 1.3 } }  -- R_e, Eq. 20
M.concrete_volume = 0.024  -- m^3 (24 L, section 3.3)
M.mortar_density = 2150    -- kg/m^3 (Table 2)

return M
