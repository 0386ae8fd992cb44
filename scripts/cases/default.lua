-- The default case (sccflow with no script): the paper's L-box, concrete No. 1, 25 mm, 15 s.
-- The paper's L-box with rebars, SPMP, concrete No. 1 (simplified VGM, wall slip, rebar restraint;
-- Table 4), at 25 mm particles so that it finishes in a few minutes on a small machine. Every --set
-- of lbox_spmp.lua applies here too:
--   sccflow scripts/cases/default.lua --set spacing=0.0125
params = params or {}
if params.spacing == nil then params.spacing = 0.025 end
-- 15 s of flow (81 s on 2 cores, docs/benchmarks.md session 24). The concrete then still creeps
-- (at 25 mm it meets the rest rule of docs/lbox.md at 65.7 s), so the run says "flow NOT stopped"
-- and prints the rates; --set t_end=90 runs it to rest (about 6 minutes on 2 cores).
if params.t_end == nil then params.t_end = 15 end
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or "./"
return dofile(here .. "lbox_spmp.lua")
