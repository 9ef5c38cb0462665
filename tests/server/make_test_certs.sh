#!/bin/sh
# Writes throw-away TLS material for the security tests into OUT_DIR (run by ctest as a fixture):
#   ca.pem             the trusted CA; server.pem/.key (localhost, 127.0.0.1) and
#                      client.pem/.key signed by it
#   other-ca.pem       an unrelated CA; other-client.pem/.key signed by it
# EC P-256 keys, valid for ten years. Needs the openssl command (Debian package openssl).
set -eu
out=${1:?usage: make_test_certs.sh OUT_DIR}
mkdir -p "$out"
cd "$out"
days=3650

ca() {  # ca NAME SUBJECT
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days $days \
    -subj "/CN=$2" -keyout "$1.key" -out "$1.pem" \
    -addext basicConstraints=critical,CA:TRUE -addext keyUsage=critical,keyCertSign,cRLSign \
    2>/dev/null
}

leaf() {  # leaf NAME CA SUBJECT EXTENSIONS
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$3" \
    -keyout "$1.key" -out "$1.csr" 2>/dev/null
  printf '%s\n' "$4" > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$2.pem" -CAkey "$2.key" -CAcreateserial -days $days \
    -extfile "$1.ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}

ca ca "Symbolizer test CA"
ca other-ca "Some other CA"
leaf server ca localhost \
  "subjectAltName=DNS:localhost,DNS:symbolizer.test,IP:127.0.0.1
extendedKeyUsage=serverAuth"
leaf client ca "test client" "extendedKeyUsage=clientAuth"
leaf other-client other-ca "stranger" "extendedKeyUsage=clientAuth"
printf 'test-token-%s\n' "$(openssl rand -hex 16)" > token.txt
printf 'wrong-token\n' > wrong-token.txt
