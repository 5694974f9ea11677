"""`anv1 center --robot tcps://... --ca FILE` converging over the TLS path to the real libqi:

    anv1 center --(tcps://, verified)--> tls_front.py --(tcp)--> libqi_relay.py (a libqi session)
        --(libqi client)--> anv1 nao sim (the simulated head and camera)

The client verifies the front's certificate (self-signed for 127.0.0.1, made here with openssl) against
--ca, speaks the qi protocol through TLS to libqi's own server, and libqi's calls move the simulated
head, whose camera LocNet reads; no ground truth is relayed, so the run judges by its perception, as on
a robot. Every process is bounded in time and ended here.

Usage: center_over_tls_libqi.py /path/to/anv1
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def first_line_with(proc, prefix, what):
    for _ in range(200):
        line = proc.stdout.readline()
        if not line:
            break
        if prefix in line:
            return line[line.index(prefix):].split()[0].rstrip('",}')
    fail("%s printed no %s endpoint" % (what, prefix))


def main():
    anv1 = sys.argv[1]
    procs = []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            cert, key = os.path.join(tmp, "cert.pem"), os.path.join(tmp, "key.pem")
            subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", cert,
                            "-days", "1", "-subj", "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1"],
                           check=True, capture_output=True, timeout=60)
            sim = subprocess.Popen([anv1, "nao", "sim", "--listen", "tcp://127.0.0.1:0", "--start", "left",
                                    "--duration", "150"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            procs.append(sim)
            sim_url = json.loads(sim.stdout.readline())["listening"]
            relay = subprocess.Popen([sys.executable, os.path.join(HERE, "libqi_relay.py"), sim_url],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            procs.append(relay)
            relay_url = first_line_with(relay, "tcp://127.0.0.1:", "libqi_relay.py")
            front = subprocess.Popen([sys.executable, os.path.join(HERE, "tls_front.py"), relay_url, cert, key],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            procs.append(front)
            front_url = first_line_with(front, "tcps://127.0.0.1:", "tls_front.py")
            out = os.path.join(tmp, "run")
            run = subprocess.run([anv1, "center", "--robot", front_url, "--ca", cert, "--start", "left", "--seed", "1",
                                  "--generations", "10", "--threads", "1",
                                  "--quiet", "--out", out], capture_output=True, text=True, timeout=150)
            if run.returncode != 0:
                fail("center over TLS to libqi: rc %d: %s" % (run.returncode, run.stderr.strip()[-500:]))
            summary = json.load(open(os.path.join(out, "summary.json")))
            if not summary["converged"] or summary["robot"] != front_url or summary["judge"] != "auto":
                fail("did not converge over TLS to libqi: %r" % {k: summary.get(k) for k in
                                                                 ("converged", "generations", "robot", "stop_reason")})
            print(json.dumps({"converged": True, "generations": summary["generations"], "robot": front_url,
                              "seconds": summary["seconds"]}))
    finally:
        for p in procs:
            p.kill()
            p.wait()


if __name__ == "__main__":
    main()
