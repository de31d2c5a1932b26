#!/usr/bin/env bash
# flock-view beside a 5-vehicle swarm (flock-swarm --view, issue 15):
#  - the page is served at / (self-contained: no http(s) URL to fetch), 404 elsewhere;
#  - a plain WebSocket client gets the hello (d_t, the leader's path) and frames whose vehicle
#    count and modes match the swarm's own status files;
#  - a Foxglove client (subprotocol foxglove.websocket.v1) gets serverInfo and advertise,
#    subscribes, and receives binary messageData: a foxglove.SceneUpdate with one entity per
#    vehicle, and the metrics;
#  - a real browser (Debian's chromium, headless) loads the page, draws every vehicle and the
#    order chart (read from the page's own state in the DOM), and takes a screenshot.
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((148 + DOMAIN_SHIFT))
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
PORT=$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 70 --out "$WORK/run" --domain "$DOM" --swarm it-view \
  --no-plot --view --view-port "$PORT" --view-arg=--client-buffer-kib --view-arg=4 > "$WORK/swarm.out" 2>&1 &
PIDS+=($!)
SWARM=$!
grep_wait() {  # grep_wait PATTERN FILE SECONDS
  local end=$((SECONDS + $3))
  until grep -q "$1" "$2" 2>/dev/null; do [ $SECONDS -lt $end ] || fail "waited $3 s for '$1' in $(basename "$2")"; sleep 0.2; done
}
grep_wait "flock-view: http://127.0.0.1:$PORT/" "$WORK/swarm.out" 30
echo "ok:   flock-swarm --view printed the URL"
grep_wait "^t= *8.0 s" "$WORK/swarm.out" 90

# http_status PATH [OUT]: the status of GET http://127.0.0.1:PORT/PATH (the body to OUT), from Python.
http_status() {
  "$PY" - "http://127.0.0.1:$PORT$1" "${2:-/dev/null}" <<'PYGET'
import sys, urllib.error, urllib.request
try:
    r = urllib.request.urlopen(sys.argv[1], timeout=10)
    open(sys.argv[2], "wb").write(r.read())
    print(r.status)
except urllib.error.HTTPError as e:
    print(e.code)
except OSError:
    print(0)
PYGET
}
[ "$(http_status / "$WORK/page.html")" = 200 ] || fail "GET / failed"
grep -q "<canvas id=\"plan\"" "$WORK/page.html" || fail "the page has no plan view"
! grep -Eq "(src|href)=\"(https?:)?//" "$WORK/page.html" || fail "the page loads something from elsewhere"
[ "$(http_status /nothing)" = 404 ] || fail "GET /nothing was not 404"
echo "ok:   the page is served at / (self-contained), 404 elsewhere"

"$PY" - "$PORT" "$WORK" <<'PYCLIENT' || fail "WebSocket clients"
import asyncio, json, struct, sys
import websockets
port, work = sys.argv[1], sys.argv[2]
url = f"ws://127.0.0.1:{port}/"
async def plain():
    async with websockets.connect(url) as ws:
        hello = json.loads(await asyncio.wait_for(ws.recv(), 10))
        assert hello["type"] == "hello" and abs(hello["desired_distance_m"] - 0.5165) < 1e-3, hello
        assert len(hello["leader_path_m"]) > 10, "no leader path"
        frames = [json.loads(await asyncio.wait_for(ws.recv(), 10)) for _ in range(10)]
    f = frames[-1]
    json.dump(f, open(f"{work}/frame.json", "w"))
    assert all(x["type"] == "frame" for x in frames)
    ts = [x["t_s"] for x in frames]
    assert all(b > a for a, b in zip(ts, ts[1:])), "frames not in order"
    rate = (len(ts) - 1) / (ts[-1] - ts[0])
    assert 8 <= rate <= 25, f"{rate:.1f} frames/s"
    print(f"ok:   plain client: hello, then frames at {rate:.1f}/s with {len(f['vehicles'])} vehicles")
async def foxglove():
    async with websockets.connect(url, subprotocols=["foxglove.websocket.v1"]) as ws:
        assert ws.subprotocol == "foxglove.websocket.v1"
        info = json.loads(await asyncio.wait_for(ws.recv(), 10))
        adv = json.loads(await asyncio.wait_for(ws.recv(), 10))
        assert info["op"] == "serverInfo" and "json" in info["supportedEncodings"], info
        assert adv["op"] == "advertise"
        by_topic = {c["topic"]: c for c in adv["channels"]}
        scene, metrics = by_topic["/flock/scene"], by_topic["/flock/metrics"]
        assert scene["schemaName"] == "foxglove.SceneUpdate" and scene["encoding"] == "json"
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 11, "channelId": scene["id"]},
                                                                      {"id": 12, "channelId": metrics["id"]}]}))
        got = {}
        while len(got) < 2:
            m = await asyncio.wait_for(ws.recv(), 10)
            assert isinstance(m, bytes) and m[0] == 0x01, "not a messageData frame"
            sub, stamp_ns = struct.unpack_from("<IQ", m, 1)
            assert stamp_ns > 1.6e18, "timestamp is not wall-clock ns"
            got[sub] = json.loads(m[13:])
        ids = sorted(e["id"] for e in got[11]["entities"])
        assert ids == [f"vehicle-{i}" for i in range(1, 6)], ids
        assert all(len(e["spheres"]) == 1 for e in got[11]["entities"])
        assert got[12]["vehicles"] == 5 and 0.0 <= got[12]["order"] <= 1.0, got[12]
        await ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": [11, 12]}))
    print(f"ok:   Foxglove client: serverInfo, advertise, SceneUpdate with {len(ids)} entities, metrics")
async def abuse():
    # Malformed messages on both protocols: ignored (read-only server), the connection lives on.
    async with websockets.connect(url) as ws:
        await ws.recv()
        for junk in ["not json", "{\"op\": \"subscribe\"}", "[1, 2", "\u0000" * 100, "{}" * 10000]:
            await ws.send(junk)
        await ws.send(b"\x00\xff binary junk")
        assert json.loads(await asyncio.wait_for(ws.recv(), 10))["type"] == "frame"
    async with websockets.connect(url, subprotocols=["foxglove.websocket.v1"]) as ws:
        await ws.recv(); await ws.recv()
        for junk in [{"op": "subscribe", "subscriptions": "x"}, {"op": "subscribe", "subscriptions": [{"id": -1, "channelId": 1}]},
                     {"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 99}]}, {"op": "unsubscribe", "subscriptionIds": [None]},
                     {"op": "advertise", "channels": []}, {"op": 5}]:
            await ws.send(json.dumps(junk))
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 3, "channelId": 2}]}))
        m = await asyncio.wait_for(ws.recv(), 10)
        assert isinstance(m, bytes) and struct.unpack_from("<I", m, 1)[0] == 3
    print("ok:   malformed messages on both protocols are ignored; the connections keep working")
    # 20 clients at once, each gets frames.
    async def one():
        async with websockets.connect(url) as ws:
            await ws.recv()
            return json.loads(await asyncio.wait_for(ws.recv(), 15))["type"]
    kinds = await asyncio.gather(*[one() for _ in range(20)])
    assert kinds == ["frame"] * 20, kinds
    print("ok:   20 clients at once each got frames")
asyncio.run(plain())
asyncio.run(foxglove())
asyncio.run(abuse())
PYCLIENT
# A client that never reads: once its unsent bytes pass --client-buffer-kib (4 KiB here, 256 by
# default) the server keeps one frame waiting for it and drops the older ones (its memory stays
# bounded); everyone else is unaffected.
VIEW_PID=$(pgrep -f "flock-view .*--port $PORT" | head -1)
[ -n "$VIEW_PID" ] || fail "no flock-view process"
rss_kb() { awk '/VmRSS/ {print $2}' "/proc/$VIEW_PID/status"; }
RSS0=$(rss_kb)
"$PY" - "$PORT" <<'PYSTALL' &
import base64, os, socket, sys, time
s = socket.socket()
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # before connect: a small window
s.connect(("127.0.0.1", int(sys.argv[1])))
key = base64.b64encode(os.urandom(16)).decode()
s.sendall(f"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode())
time.sleep(60)  # and never read
PYSTALL
STALL=$!
PIDS+=($STALL)
wait_for "any(int(n) > 0 for n in re.findall(r'(\\d+) dropped', out('run/logs/view.log')))" 40 \
  "flock-view dropped frames for the client that never reads"
RSS1=$(rss_kb)
echo "ok:   a client that never reads: frames dropped for it, flock-view RSS ${RSS0} kB -> ${RSS1} kB"
[ "$RSS1" -lt $((RSS0 + 20000)) ] || fail "flock-view grew by more than 20 MB with a stalled client (${RSS0} -> ${RSS1} kB)"
[ "$(http_status /)" = 200 ] || fail "the page stopped being served beside the stalled client"
kill "$STALL" 2>/dev/null || true
check 'len(json.load(open(os.path.join(os.path.dirname(run), "frame.json")))["vehicles"]) == 5' "the view shows the 5 vehicles"
check 'sorted(v["mode"] for v in json.load(open(os.path.join(os.path.dirname(run), "frame.json")))["vehicles"]) == sorted(st(n)["mode"] for n in ["leader", "agent-2", "agent-3", "agent-4", "agent-5"])' \
  "… in the modes their own status files report"

CHROME=$(command -v chromium || true)
if [ -z "$CHROME" ]; then
  echo "skip: no chromium for the browser check (scripts/install-deps.sh installs it)"
else
  # The browser is driven over the DevTools protocol (its WebSocket, from Python): load the page,
  # read the page's own state (window.flockView) in real time until the swarm is drawn, then take
  # a screenshot of what it drew.
  CDP_PORT=$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  "$CHROME" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --user-data-dir="$WORK/chromium" \
    --remote-debugging-address=127.0.0.1 --remote-debugging-port="$CDP_PORT" --window-size=1400,900 about:blank \
    > "$WORK/chromium.log" 2>&1 &
  PIDS+=($!)
  "$PY" - "$CDP_PORT" "http://127.0.0.1:$PORT/" "$WORK/view.png" <<'PYCDP' || fail "the browser did not draw the swarm (see $WORK/chromium.log)"
import asyncio, base64, json, sys, time, urllib.request
import websockets
cdp_port, url, png = sys.argv[1], sys.argv[2], sys.argv[3]
deadline = time.time() + 30
while True:  # the DevTools endpoint comes up with the browser
    try:
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{cdp_port}/json/list", timeout=2))
        page = next(t for t in targets if t["type"] == "page")
        break
    except Exception:
        if time.time() > deadline:
            raise SystemExit("no DevTools page target")
        time.sleep(0.3)
async def main():
    async with websockets.connect(page["webSocketDebuggerUrl"], max_size=None) as ws:
        n = 0
        async def call(method, **params):
            nonlocal n
            n += 1
            await ws.send(json.dumps({"id": n, "method": method, "params": params}))
            while True:
                r = json.loads(await asyncio.wait_for(ws.recv(), 20))
                if r.get("id") == n:
                    return r["result"]
        await call("Page.navigate", url=url)
        state, end = None, time.time() + 40
        expr = "JSON.stringify(window.flockView ? {frames: flockView.frames, vehicles: flockView.vehicles, modes: flockView.modes, orderPoints: flockView.orderPoints, ids: flockView.last ? flockView.last.vehicles.map(v => v.id) : []} : null)"
        while time.time() < end:
            r = await call("Runtime.evaluate", expression=expr, returnByValue=True)
            state = json.loads(r["result"].get("value") or "null")
            if state and state["vehicles"] == 5 and state["orderPoints"] >= 10:
                break
            await asyncio.sleep(0.5)
        assert state and state["vehicles"] == 5 and sorted(state["ids"]) == [1, 2, 3, 4, 5], state
        assert state["orderPoints"] >= 10 and sum(state["modes"].values()) == 5, state
        dom = await call("Runtime.evaluate", expression="document.getElementById('state').textContent", returnByValue=True)
        assert json.loads(dom["result"]["value"])["vehicles"] == 5, "the DOM's #state disagrees"
        shot = await call("Page.captureScreenshot", format="png")
        open(png, "wb").write(base64.b64decode(shot["data"]))
        print(f"ok:   chromium drew {state['vehicles']} vehicles ({state['modes']}), {state['orderPoints']} order points after {state['frames']} frames")
asyncio.run(main())
PYCDP
  [ -s "$WORK/view.png" ] || fail "no screenshot"
  echo "ok:   screenshot $WORK/view.png ($(stat -c %s "$WORK/view.png") bytes)"
fi
wait "$SWARM" || fail "flock-swarm exited $?"
check 'any(c["name"] == "view" and c["last_exit"] == "exit 0" for c in sup["children"])' "flock-view ended cleanly with the run"
check 's["unsafe_steps"] == 0' "no unsafe step"
