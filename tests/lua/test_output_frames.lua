-- Frame times in the XDMF file increase strictly (a repeated time makes ParaView show nothing for
-- that time), including the final frame when the last step overshoots a frame time.
local scc = require "scc"
local E = scc.expect
local dir = os.getenv("TMPDIR") or "/tmp"
for _, t_end in ipairs{ 0.01, 0.0075 } do
  scc.test(("frame times increase strictly, the last is the final state (t_end %g s)"):format(t_end), function()
    local out = string.format("%s/scc_test_frames_%d_%s.h5", dir, os.time(), tostring(t_end))
    local scene = scc.scene{ dim = 2, spacing = 0.01, dt_max = 1e-3 }
    local tank = scc.geometry.open_box{ min = { 0, 0 }, max = { 0.05, 0.05 } }
    scene:walls(tank, { name = "tank" })
    scene:material{ name = "w", density = 1000, model = "newtonian", viscosity = 1 }
    scene:fill(scc.geometry.box{ min = { 0, 0 }, max = { 0.05, 0.03 } }, "w", { formwork = tank })
    local r = scene:run{ t_end = t_end, output = out, every = 0.0025, progress = false }
    local xmf = assert(io.open((out:gsub("%.h5$", ".xmf")))):read("a")
    local times = {}
    for v in xmf:gmatch('<Time Value="([^"]+)"') do times[#times + 1] = tonumber(v) end
    E.equal(#times, r.frames, "frames the xmf lists against those the run wrote")
    for i = 2, #times do
      E.that(times[i] > times[i - 1], ("frame %d at t = %g does not follow t = %g"):format(i, times[i], times[i - 1]))
    end
    E.near(times[#times], r.time, 1e-12, "the last frame is the final state")
    print(("t_end %g: %d frames, last at %g s"):format(t_end, #times, times[#times]))
    os.remove(out)
    os.remove((out:gsub("%.h5$", ".xmf")))
  end)
end
