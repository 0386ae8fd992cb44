-- Mesh files for the fuzzer: a valid closed cube in each format (OFF, OBJ, STL ascii and binary,
-- PLY) and malformed ones: empty, truncated, wrong counts, indices out of range, NaN and infinite
-- coordinates, binary garbage, huge counts in headers, open (non-closed) and degenerate surfaces.
-- write(dir) writes them all and returns the list of { file =, name =, valid = bool }.
local M = {}

-- Unit cube in [0, 0.16]^3 (so a scene at l0 = 0.04 finds lattice points inside).
local S = 0.16
local V = { { 0, 0, 0 }, { S, 0, 0 }, { S, S, 0 }, { 0, S, 0 }, { 0, 0, S }, { S, 0, S }, { S, S, S }, { 0, S, S } }
local Q = { { 1, 4, 3, 2 }, { 5, 6, 7, 8 }, { 1, 2, 6, 5 }, { 2, 3, 7, 6 }, { 3, 4, 8, 7 }, { 4, 1, 5, 8 } }  -- outward
local function triangles(quads)
  local t = {}
  for _, q in ipairs(quads) do
    t[#t + 1] = { q[1], q[2], q[3] }
    t[#t + 1] = { q[1], q[3], q[4] }
  end
  return t
end
local TRI = triangles(Q)

local function off(verts, faces, header)
  local out = { "OFF", header or ("%d %d 0"):format(#verts, #faces) }
  for _, v in ipairs(verts) do out[#out + 1] = ("%s %s %s"):format(v[1], v[2], v[3]) end
  for _, f in ipairs(faces) do
    local idx = {}
    for k, i in ipairs(f) do idx[k] = type(i) == "number" and math.type(i) == "integer" and tostring(i - 1) or tostring(i) end
    out[#out + 1] = #f .. " " .. table.concat(idx, " ")
  end
  return table.concat(out, "\n") .. "\n"
end

local function obj(verts, faces)
  local out = {}
  for _, v in ipairs(verts) do out[#out + 1] = ("v %s %s %s"):format(v[1], v[2], v[3]) end
  for _, f in ipairs(faces) do
    local idx = {}
    for k, i in ipairs(f) do idx[k] = tostring(i) end
    out[#out + 1] = "f " .. table.concat(idx, " ")
  end
  return table.concat(out, "\n") .. "\n"
end

local function stl_ascii(verts, tris)
  local out = { "solid cube" }
  for _, t in ipairs(tris) do
    out[#out + 1] = "  facet normal 0 0 0"
    out[#out + 1] = "    outer loop"
    for _, i in ipairs(t) do
      local v = verts[i]
      out[#out + 1] = ("      vertex %s %s %s"):format(v[1], v[2], v[3])
    end
    out[#out + 1] = "    endloop"
    out[#out + 1] = "  endfacet"
  end
  out[#out + 1] = "endsolid cube"
  return table.concat(out, "\n") .. "\n"
end

local function stl_binary(verts, tris, count)
  local parts = { ("x"):rep(80), string.pack("<I4", count or #tris) }
  for _, t in ipairs(tris) do
    local p = { string.pack("<fff", 0, 0, 0) }
    for _, i in ipairs(t) do
      local v = verts[i]
      p[#p + 1] = string.pack("<fff", v[1], v[2], v[3])
    end
    p[#p + 1] = string.pack("<I2", 0)
    parts[#parts + 1] = table.concat(p)
  end
  return table.concat(parts)
end

local function ply(verts, faces, nv, nf)
  local out = { "ply", "format ascii 1.0", ("element vertex %s"):format(nv or #verts), "property float x",
                "property float y", "property float z", ("element face %s"):format(nf or #faces),
                "property list uchar int vertex_indices", "end_header" }
  for _, v in ipairs(verts) do out[#out + 1] = ("%s %s %s"):format(v[1], v[2], v[3]) end
  for _, f in ipairs(faces) do
    local idx = {}
    for k, i in ipairs(f) do idx[k] = tostring(i - 1) end
    out[#out + 1] = #f .. " " .. table.concat(idx, " ")
  end
  return table.concat(out, "\n") .. "\n"
end

local function with(verts, k, value)  -- copy of verts with vertex k set to value
  local c = {}
  for i, v in ipairs(verts) do c[i] = { v[1], v[2], v[3] } end
  c[k] = value
  return c
end
local function without(list, k)
  local c = {}
  for i, v in ipairs(list) do if i ~= k then c[#c + 1] = v end end
  return c
end

local function garbage(n, seed)
  local s, out = seed, {}
  for i = 1, n do
    s = (s * 1103515245 + 12345) % 2147483648
    out[i] = string.char(s % 256)
  end
  return table.concat(out)
end

function M.list()
  local good_off = off(V, Q)
  local cases = {
    { "cube.off", good_off, true },
    { "cube.obj", obj(V, Q), true },
    { "cube_ascii.stl", stl_ascii(V, TRI), true },
    { "cube_binary.stl", stl_binary(V, TRI), true },
    { "cube.ply", ply(V, Q), true },
    { "inward.off", off(V, (function() local f = {} for i, q in ipairs(Q) do f[i] = { q[4], q[3], q[2], q[1] } end return f end)()), true },
    { "empty.off", "", false },
    { "header_only.off", "OFF\n", false },
    { "no_faces.off", off(V, {}), false },
    { "truncated.off", good_off:sub(1, #good_off // 2), false },
    { "count_high.off", off(V, Q, "8 12 0"), false },
    { "count_low.off", off(V, Q, "4 2 0"), false },
    { "count_huge.off", off(V, Q, "4000000000 4000000000 0"), false },
    { "count_negative.off", off(V, Q, "-8 -6 0"), false },
    { "index_range.off", off(V, with(Q, 1, { 1, 4, 3, 99 })), false },
    { "index_negative.off", off(V, with(Q, 1, { 1, 4, 3, "-5" })), false },
    { "face_2.off", off(V, with(Q, 1, { 1, 4 })), false },
    { "face_0.off", "OFF\n8 1 0\n" .. good_off:match("^OFF\n[^\n]*\n(.-)4 ") .. "0\n", false },
    { "nan.off", off(with(V, 7, { "nan", "nan", "nan" }), Q), false },
    { "inf.off", off(with(V, 7, { "inf", "0", "-inf" }), Q), false },
    { "huge_coords.off", off(with(V, 7, { "1e300", "1e300", "1e300" }), Q), false },
    { "open.off", off(V, without(Q, 2)), false },
    { "degenerate.off", off({ { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } }, { { 1, 2, 3 }, { 1, 3, 4 }, { 1, 4, 2 }, { 2, 4, 3 } }), false },
    { "flat.off", off({ { 0, 0, 0 }, { S, 0, 0 }, { S, S, 0 }, { 0, S, 0 } }, { { 1, 2, 3 }, { 1, 3, 4 }, { 1, 3, 2 }, { 1, 4, 3 } }), false },
    { "duplicate_face.off", off(V, (function() local f = { table.unpack(Q) } f[#f + 1] = Q[1] return f end)()), nil },  -- exact duplicates are dropped (as STL vertices are merged): either is right
    { "nonmanifold.off", off(V, (function() local f = { table.unpack(TRI) } f[#f + 1] = { 1, 7, 2 } return f end)()), false },
    { "garbage.off", "OFF\n" .. garbage(600, 7), false },
    { "garbage.stl", garbage(2000, 11), false },
    { "garbage.obj", garbage(700, 13), false },
    { "garbage.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
        .. "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n" .. garbage(50, 17), false },
    { "text.stl", "solid x\nthis is not an stl file\n", false },
    { "truncated_ascii.stl", stl_ascii(V, TRI):sub(1, 700), false },
    { "nan_ascii.stl", stl_ascii(with(V, 3, { "nan", "0", "0" }), TRI), false },
    { "binary_count_huge.stl", stl_binary(V, TRI, 0xFFFFFFFF), false },
    { "binary_count_zero.stl", stl_binary(V, TRI, 0), false },
    { "binary_truncated.stl", stl_binary(V, TRI):sub(1, 300), false },
    { "binary_nan.stl", stl_binary(with(V, 1, { 0 / 0, 0, 0 }), TRI), false },
    { "binary_open.stl", stl_binary(V, without(TRI, 3)), false },
    { "obj_index_zero.obj", obj(V, with(Q, 1, { 0, 4, 3, 2 })), false },
    { "obj_index_range.obj", obj(V, with(Q, 1, { 1, 4, 3, 200 })), false },
    { "obj_index_negative.obj", obj(V, with(Q, 1, { -1, -2, -3, -100 })), false },
    { "obj_nan.obj", obj(with(V, 2, { "nan", "nan", "0" }), Q), false },
    { "obj_no_faces.obj", obj(V, {}), false },
    { "obj_text.obj", "v a b c\nf x y z\n", false },
    { "ply_count_huge.ply", ply(V, Q, "4000000000", "6"), false },
    { "ply_count_high.ply", ply(V, Q, "9", "6"), false },
    { "ply_index_range.ply", ply(V, with(Q, 1, { 1, 4, 3, 99 })), false },
    { "ply_nan.ply", ply(with(V, 5, { "nan", "0", "0" }), Q), false },
    { "ply_header_only.ply", "ply\nformat ascii 1.0\nend_header\n", false },
    { "unknown.xyz", good_off, false },
    { "noext", good_off, false },
  }
  return cases
end

function M.write(dir)
  local out = {}
  for _, c in ipairs(M.list()) do
    local path = dir .. "/" .. c[1]
    local f = assert(io.open(path, "wb"))
    f:write(c[2])
    f:close()
    out[#out + 1] = { file = path, name = c[1], valid = c[3] }
  end
  return out
end

-- The script that loads one mesh and uses it as walls and as the fill region (3D, l0 = 0.04).
function M.script(file)
  return table.concat({
    'local scc = require "scc"',
    "local g = scc.geometry",
    ("local s = g.mesh{ file = %q }"):format(file),
    "local v, b = s:volume(), s:bounds()",
    "local c = s:contains(0.08, 0.08, 0.08), s:distance(1, 1, 1), s:closest_point(0.08, 0.08, 0.08)",
    "local scene = scc.scene{ dim = 3, spacing = 0.04 }",
    "local m = scene:material{ name = 'w' }",
    "scene:walls(s, { name = 'mesh' })",
    "scene:fill(s, m, { formwork = s })",
    "scene:run{ t_end = 0.01, progress = false }",
    "",
  }, "\n")
end

return M
