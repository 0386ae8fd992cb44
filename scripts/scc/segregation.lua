-- Segregation probes for two-phase concrete (reference paper sections 3.3, 4.3): the CA volume
-- fraction in a box, per zone and per layer (the upper and lower half of the local concrete
-- depth), and Eq. 20's deviation R_e from measured fractions. Each fluid particle stands for one
-- l0^d cell, so a volume fraction is a count ratio: CA EPs / all fluid particles in the part.
--
-- The functions take a particle set {dim =, position = {x1, y1, (z1,) ...}, ca = {true, ...}}:
-- from a scene with M.particles(scene, dim) (CA = particles of a rigid body), or built by hand.
local M = {}

function M.particles(scene, dim)
  if dim ~= 2 and dim ~= 3 then error("segregation.particles: dim: expected 2 or 3 (the scene's), got " .. tostring(dim), 2) end
  local pos = scene:field("position", { flat = true, fluid = true })
  local body = scene:field("body", "fluid")
  local ca = {}
  for i, b in ipairs(body) do ca[i] = b > 0 end
  return { dim = dim, position = pos, ca = ca }
end

-- The same set from a frame file of a run (scc.read_frame(path, {"position", "kind", "body"})):
-- its fluid particles (kind 0), CA = particles of a rigid body (body > 0).
function M.frame_particles(frame, dim)
  local where = "segregation.frame_particles"
  if dim ~= 2 and dim ~= 3 then error(where .. ": dim: expected 2 or 3 (the run's), got " .. tostring(dim), 2) end
  local f = type(frame) == "table" and frame.fields
  if type(f) ~= "table" or not (f.position and f.kind and f.body) then
    error(where .. ": expected a frame from scc.read_frame with the fields position, kind and body", 2)
  end
  local pos, ca = {}, {}
  for i = 1, #f.kind do
    if f.kind[i] == 0 then
      for a = 1, dim do pos[#pos + 1] = f.position[(i - 1) * 3 + a] end
      ca[#ca + 1] = f.body[i] > 0
    end
  end
  return { dim = dim, position = pos, ca = ca }
end

-- The frame files of a run, in order: <run>.frames/00000.h5, 00001.h5, ... for run = "<run>.h5"
-- (what has been written so far, for a run that is finished, stopped or still going; {} if none).
function M.frame_files(run)
  if type(run) ~= "string" or not run:match("%.h5$") then
    error("segregation.frame_files: expected a run's .h5 file, got " .. tostring(run), 2)
  end
  local dir, out = run:gsub("%.h5$", ".frames/"), {}
  while true do
    local file = dir .. ("%05d.h5"):format(#out)
    local fh = io.open(file, "rb")
    if not fh then return out end
    fh:close()
    out[#out + 1] = file
  end
end

local function check_set(set, where)
  if type(set) ~= "table" or (set.dim ~= 2 and set.dim ~= 3) or type(set.position) ~= "table" or type(set.ca) ~= "table" then
    error(where .. ": expected a particle set {dim =, position =, ca =} (segregation.particles), got " .. type(set), 3)
  end
  if #set.position ~= set.dim * #set.ca then
    error(("%s: particle set: %d position numbers for %d particles in %dD"):format(where, #set.position, #set.ca, set.dim), 3)
  end
end

local function inside(set, i, lo, hi)
  local d = set.dim
  for a = 1, d do
    local x = set.position[(i - 1) * d + a]
    if x < lo[a] or x > hi[a] then return false end
  end
  return true
end

-- CA volume fraction in the box {min, max} (vectors of dim numbers). Returns fraction (NaN when
-- the box holds no concrete), CA count, count.
function M.fraction_in_box(set, lo, hi)
  check_set(set, "segregation.fraction_in_box")
  local n, c = 0, 0
  for i = 1, #set.ca do
    if inside(set, i, lo, hi) then
      n = n + 1
      if set.ca[i] then c = c + 1 end
    end
  end
  return n > 0 and c / n or 0 / 0, c, n
end

-- Per zone: the total CA fraction and that of the lower and upper layer. zones = array of
-- {name =, min =, max =} boxes (the vertical axis is the last coordinate; a zone's floor is its
-- min there). opts.spacing = l0 (m, required): the particles of a zone are binned into vertical
-- columns of l0 x l0 (l0 in 2D); a column's depth is its highest particle + l0/2 - floor, and a
-- particle is in the lower layer below half its column's depth, upper above (a particle exactly at
-- the half counts half to each). Returns an array of {name, total, lower, upper, count, depth}
-- with fractions in [0, 1] (NaN for an empty part) and depth the zone's mean column depth (m).
function M.zones(set, zones, opts)
  local where = "segregation.zones"
  check_set(set, where)
  local l0 = opts and opts.spacing
  if type(l0) ~= "number" or not (l0 > 0) then error(where .. ": spacing: expected > 0 (m), got " .. tostring(l0), 2) end
  if type(zones) ~= "table" or #zones == 0 then error(where .. ": zones: expected an array of {name =, min =, max =}", 2) end
  local d, out = set.dim, {}
  for z, zone in ipairs(zones) do
    if type(zone.min) ~= "table" or type(zone.max) ~= "table" or #zone.min < d or #zone.max < d then
      error(("%s: zones[%d]: expected {name =, min = {%d numbers}, max = {%d numbers}}"):format(where, z, d, d), 2)
    end
    local floor = zone.min[d]
    local cols, members = {}, {}
    for i = 1, #set.ca do
      if inside(set, i, zone.min, zone.max) then
        local b = (i - 1) * d
        local ci = math.floor((set.position[b + 1] - zone.min[1]) / l0)
        local cj = d == 3 and math.floor((set.position[b + 2] - zone.min[2]) / l0) or 0
        local key = ci * 1048576 + cj
        local top = set.position[b + d] + l0 / 2
        if not cols[key] or top > cols[key] then cols[key] = top end
        members[#members + 1] = { i = i, key = key }
      end
    end
    local lw, lc, uw, uc, n, c = 0, 0, 0, 0, 0, 0
    for _, m in ipairs(members) do
      local split = floor + (cols[m.key] - floor) / 2
      local h = set.position[(m.i - 1) * d + d]
      local wl = h < split - 1e-9 * l0 and 1 or (h > split + 1e-9 * l0 and 0 or 0.5)
      local is_ca = set.ca[m.i] and 1 or 0
      lw, lc = lw + wl, lc + wl * is_ca
      uw, uc = uw + (1 - wl), uc + (1 - wl) * is_ca
      n, c = n + 1, c + is_ca
    end
    local depth, nc = 0, 0
    for _, top in pairs(cols) do depth, nc = depth + (top - floor), nc + 1 end
    out[z] = { name = zone.name or tostring(z), total = n > 0 and c / n or 0 / 0,
               lower = lw > 0 and lc / lw or 0 / 0, upper = uw > 0 and uc / uw or 0 / 0,
               count = n, depth = nc > 0 and depth / nc or 0 }
  end
  return out
end

-- Eq. 20: R_e = sqrt(sum_i (V_s^i - V_t^i)^2 / n) over the n zones (the paper: A-D, n = 4), in the
-- unit of the fractions given (the paper: percent). simulated, measured: arrays of n numbers.
function M.deviation(simulated, measured)
  local where = "segregation.deviation"
  if type(simulated) ~= "table" or type(measured) ~= "table" or #simulated ~= #measured or #simulated == 0 then
    error(("%s: expected two arrays of the same length >= 1, got %s and %s"):format(where,
          type(simulated) == "table" and #simulated .. " numbers" or type(simulated),
          type(measured) == "table" and #measured .. " numbers" or type(measured)), 2)
  end
  local s = 0
  for i = 1, #simulated do
    local a, b = simulated[i], measured[i]
    if type(a) ~= "number" or a ~= a then error(where .. ": simulated[" .. i .. "]: expected a number, got " .. tostring(a), 2) end
    if type(b) ~= "number" or b ~= b then error(where .. ": measured[" .. i .. "]: expected a number, got " .. tostring(b), 2) end
    s = s + (a - b) ^ 2
  end
  return math.sqrt(s / #simulated)
end

-- The L-box zones A-D of scripts/scc/lbox.lua as boxes: the x ranges of info.options.zones, the
-- whole width, from the floor (z = 0; y = 0 in 2D) up.
function M.lbox_zones(info)
  local o, out = info.options, {}
  for k, z in ipairs(o.zones) do
    if o.dim == 3 then out[k] = { name = string.char(64 + k), min = { z[1], -1, 0 }, max = { z[2], 1, 2 } }
    else out[k] = { name = string.char(64 + k), min = { z[1], 0 }, max = { z[2], 2 } } end
  end
  return out
end

return M
