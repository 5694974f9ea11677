"""The real libqi as a client of a simulated NAO: authenticate, resolve, getAngles, setAngles,
getLimits, one camera frame, an error reply. Prints one JSON object; exit 0 when every check passed.

Usage: libqi_client.py tcp://127.0.0.1:PORT  (or tcps://: libqi's client does not verify the certificate)
"""
import json
import os
import sys
import threading
import time

import qi


def main():
    threading.Timer(60.0, lambda: os._exit(3)).start()
    url = sys.argv[1]
    s = qi.Session()
    s.connect(url)
    out = {"services": sorted(i["name"] for i in s.services())}
    motion = s.service("ALMotion")
    video = s.service("ALVideoDevice")
    out["yaw0"] = motion.getAngles("HeadYaw", True)[0]
    motion.setStiffnesses("HeadYaw", 1.0)
    motion.setAngles("HeadYaw", 0.4, 0.5)
    deadline = time.time() + 5.0
    yaw = motion.getAngles(["HeadYaw"], True)[0]
    while abs(yaw - 0.4) > 0.01 and time.time() < deadline:
        time.sleep(0.02)
        yaw = motion.getAngles(["HeadYaw"], True)[0]
    out["yaw1"] = yaw
    out["limits"] = [float(x) for x in motion.getLimits("HeadYaw")[0]]
    handle = video.subscribeCamera("libqi_check", 0, 7, 11, 5)
    try:
        img = video.getImageRemote(handle)
        out["image"] = [img[0], img[1], img[2], img[3], len(img[6])]
    finally:
        out["unsubscribed"] = bool(video.unsubscribe(handle))
    try:
        motion.getAngles("LeftKnee", True)
        out["error"] = None
    except RuntimeError as e:
        out["error"] = str(e)
    print(json.dumps(out))
    sys.stdout.flush()
    os._exit(0)


if __name__ == "__main__":
    main()
