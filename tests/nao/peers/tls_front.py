"""A TLS terminator before a libqi server, so that a tcps:// client reaches real libqi: libqi's Python
server cannot be given a certificate, so Python's ssl module serves TLS here and forwards the plain
bytes to libqi's tcp:// endpoint, and back.

Listens on 127.0.0.1:0, prints tcps://127.0.0.1:PORT on the first line of stdout, and serves until
stdin closes (the test ends) or 120 s pass.

Usage: tls_front.py tcp://127.0.0.1:BACKEND CERT.pem KEY.pem
"""
import os
import socket
import ssl
import sys
import threading


def pump(src, dst):
    try:
        while True:
            data = src.recv(65536)
            if not data:
                break
            dst.sendall(data)
    except OSError:
        pass
    for s in (src, dst):
        try:
            s.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass


def serve(conn, ctx, backend):
    try:
        conn.settimeout(10.0)  # the handshake; then the pumps block as long as the peers talk
        tls = ctx.wrap_socket(conn, server_side=True)
        tls.settimeout(None)
        plain = socket.create_connection(backend)
    except (OSError, ssl.SSLError):
        conn.close()
        return
    threading.Thread(target=pump, args=(tls, plain), daemon=True).start()
    threading.Thread(target=pump, args=(plain, tls), daemon=True).start()


def main():
    threading.Timer(120.0, lambda: os._exit(3)).start()
    url, cert, key = sys.argv[1], sys.argv[2], sys.argv[3]
    host, port = url[len("tcp://"):].rsplit(":", 1)
    ctx = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
    ctx.load_cert_chain(cert, key)
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(16)
    sys.stdout.write("tcps://127.0.0.1:%d\n" % listener.getsockname()[1])
    sys.stdout.flush()

    def accept():
        while True:
            conn, _ = listener.accept()
            threading.Thread(target=serve, args=(conn, ctx, (host, int(port))), daemon=True).start()

    threading.Thread(target=accept, daemon=True).start()
    sys.stdin.read()  # until the test closes our stdin
    os._exit(0)


if __name__ == "__main__":
    main()
