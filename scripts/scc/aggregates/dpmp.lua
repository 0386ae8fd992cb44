-- DPMP coarse-aggregate particles (Xu and Li 2021; reference paper section 2.1, Fig. 1): a CA of
-- size D is a rigid cluster of EPs at lattice points inside a spherical envelope of diameter D.
-- "The formed CA particle has a spherical envelope, but not a sphere": which lattice points it
-- takes is random. The papers give no more; this project's reading (docs/aggregates.md):
--   - EP count: the CA's own volume in lattice cells, N = max(1, round(pi D^3 / (6 l0^3))), so that
--     the CA volume bookkeeping (each EP one l0^3 cell) matches the aggregate's volume;
--   - the envelope centre at a random point of a lattice cell; the candidate points are the
--     lattice points within D/2 of it (if fewer than N, the N nearest points);
--   - the EPs grow from the candidate nearest the centre by adding random candidates that touch
--     the cluster across a face, so that a CA is one piece.
-- Offsets are integer lattice steps starting at (0, 0, 0), as the shape library gives them.
local M = {}

function M.ep_count(size, l0)
  return math.max(1, math.floor(math.pi * size ^ 3 / (6 * l0 ^ 3) + 0.5))
end

-- size: envelope diameter D (m), l0 (m), r: an rng (lib.rng). dim 3 (default) or 2 (a disc
-- envelope in the plane, N = round(pi D^2 / (4 l0^2))).
function M.offsets(size, l0, r, dim)
  if type(size) ~= "number" or not (size > 0) then error("dpmp.offsets: size: expected > 0 (m), got " .. tostring(size), 2) end
  if type(l0) ~= "number" or not (l0 > 0) then error("dpmp.offsets: l0: expected > 0 (m), got " .. tostring(l0), 2) end
  if type(r) ~= "table" or not r.uniform then error("dpmp.offsets: expected an rng (lib.rng.new(seed)) as argument 3", 2) end
  dim = dim or 3
  local want
  if dim == 3 then want = M.ep_count(size, l0)
  else want = math.max(1, math.floor(math.pi * size ^ 2 / (4 * l0 ^ 2) + 0.5)) end
  local R = size / (2 * l0)  -- envelope radius in cells
  local c = { r:uniform(), r:uniform(), dim == 3 and r:uniform() or 0 }
  local reach = math.ceil(R) + 2
  local pts = {}
  for i = -reach, reach do
    for j = -reach, reach do
      for k = (dim == 3 and -reach or 0), (dim == 3 and reach or 0) do
        local d2 = (i - c[1]) ^ 2 + (j - c[2]) ^ 2 + (k - c[3]) ^ 2
        pts[#pts + 1] = { i, j, k, d2 = d2 }
      end
    end
  end
  table.sort(pts, function(a, b) return a.d2 < b.d2 end)
  local ncand = 0
  for _, p in ipairs(pts) do if p.d2 <= R * R then ncand = ncand + 1 end end
  ncand = math.max(ncand, want)
  local key = function(i, j, k) return (i + 64) * 16384 + (j + 64) * 128 + (k + 64) end
  local cand = {}
  for q = 1, ncand do local p = pts[q]; cand[key(p[1], p[2], p[3])] = p end
  local taken, out = { [key(pts[1][1], pts[1][2], pts[1][3])] = true }, { pts[1] }
  local dirs = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } }
  while #out < want do
    local front, seen = {}, {}
    for _, p in ipairs(out) do
      for _, d in ipairs(dirs) do
        local kk = key(p[1] + d[1], p[2] + d[2], p[3] + d[3])
        if cand[kk] and not taken[kk] and not seen[kk] then seen[kk] = true; front[#front + 1] = cand[kk] end
      end
    end
    if #front == 0 then break end  -- cannot happen: the candidates are the nearest points, a ball
    table.sort(front, function(a, b) return a.d2 < b.d2 end)  -- deterministic order before the draw
    local p = front[r:int(#front)]
    taken[key(p[1], p[2], p[3])] = true
    out[#out + 1] = p
  end
  local lo = { math.huge, math.huge, math.huge }
  for _, p in ipairs(out) do for a = 1, 3 do lo[a] = math.min(lo[a], p[a]) end end
  local cells = {}
  for e, p in ipairs(out) do cells[e] = { p[1] - lo[1], p[2] - lo[2], p[3] - lo[3] } end
  return cells
end

return M
