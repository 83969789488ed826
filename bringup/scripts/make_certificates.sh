#!/usr/bin/env bash
# DDS Security files for a team (Fast DDS built-in plugins builtin.PKI-DH,
# builtin.Access-Permissions, builtin.AES-GCM-GMAC), made with openssl.
#
# usage: make_certificates.sh [--rtps-protection ENCRYPT|SIGN|NONE] OUT_DIR ROBOT_ID [ROBOT_ID...]
#
# Writes into OUT_DIR:
#   ca.pem, ca_key.pem              the team CA (identity CA and permissions CA in one), ECDSA P-256
#   robotK/cert.pem, robotK/key.pem robot K's identity, subject "CN=rendezvous_robotK,O=rendezvous",
#                                   signed by the team CA
#   governance.xml / governance.p7s every domain 0..232: allow_unauthenticated_participants false,
#                                   enable_join_access_control true, discovery / liveliness
#                                   protection ENCRYPT, rtps protection --rtps-protection (default
#                                   ENCRYPT), every rt/rendezvous/ topic with read and write access
#                                   control and data + metadata ENCRYPT
#   permissions.xml / permissions.p7s one grant per robot: its subject may publish and subscribe
#                                   every rt/rendezvous/ topic in every partition, else DENY
# The .p7s files are S/MIME documents signed by the CA (openssl smime -sign), as Fast DDS reads
# them. Idempotent: an existing CA, key or certificate is kept (so a second run, or a run with
# more robots, keeps the identities already handed out); governance and permissions are
# rewritten and re-signed for the robots listed. Exits 2 on bad arguments, 1 when openssl fails.
set -euo pipefail

if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
rtps_protection=ENCRYPT
if [ "${1:-}" = "--rtps-protection" ]; then
  rtps_protection=${2:-}
  shift 2 || true
  case "$rtps_protection" in
    ENCRYPT | SIGN | NONE) ;;
    *) echo "make_certificates.sh: --rtps-protection must be ENCRYPT, SIGN or NONE (got '$rtps_protection')" >&2; exit 2 ;;
  esac
fi
if [ $# -lt 2 ]; then
  echo "usage: make_certificates.sh [--rtps-protection ENCRYPT|SIGN|NONE] OUT_DIR ROBOT_ID [ROBOT_ID...]" >&2
  exit 2
fi
out=$1
shift
for id in "$@"; do
  if ! [[ "$id" =~ ^[0-9]+$ ]]; then
    echo "make_certificates.sh: robot id '$id' is not a non-negative integer" >&2
    exit 2
  fi
done
command -v openssl > /dev/null || { echo "make_certificates.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }
mkdir -p "$out"
cd "$out"
umask 077

# The validity of every certificate and grant (days from now / fixed window).
days=3650
not_before="2020-01-01T00:00:00"
not_after="2099-12-31T23:59:59"

if [ ! -s ca_key.pem ] || [ ! -s ca.pem ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca_key.pem
  openssl req -new -x509 -sha256 -key ca_key.pem -out ca.pem -days "$days" \
    -subj "/O=rendezvous/CN=rendezvous team CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
fi

for id in "$@"; do
  dir="robot$id"
  mkdir -p "$dir"
  if [ ! -s "$dir/key.pem" ]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
    rm -f "$dir/cert.pem"
  fi
  if [ ! -s "$dir/cert.pem" ] || ! openssl verify -CAfile ca.pem "$dir/cert.pem" > /dev/null 2>&1; then
    openssl req -new -sha256 -key "$dir/key.pem" -out "$dir/cert.csr" \
      -subj "/O=rendezvous/CN=rendezvous_robot$id"
    openssl x509 -req -sha256 -in "$dir/cert.csr" -CA ca.pem -CAkey ca_key.pem \
      -CAcreateserial -out "$dir/cert.pem" -days "$days" 2> /dev/null
    rm -f "$dir/cert.csr"
  fi
done
rm -f ca.srl

cat > governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$rtps_protection</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>rt/rendezvous/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

{
  cat <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
XML
  for id in $(printf '%s\n' "$@" | sort -n -u); do
    cat <<XML
    <grant name="rendezvous_robot$id">
      <subject_name>CN=rendezvous_robot$id,O=rendezvous</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
        <publish>
          <topics><topic>rt/rendezvous/*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>rt/rendezvous/*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
  done
  cat <<'XML'
  </permissions>
</dds>
XML
} > permissions.xml

for doc in governance permissions; do
  openssl smime -sign -in "$doc.xml" -text -out "$doc.p7s" -signer ca.pem -inkey ca_key.pem
  openssl smime -verify -in "$doc.p7s" -CAfile ca.pem -out /dev/null 2> /dev/null ||
    { echo "make_certificates.sh: $PWD/$doc.p7s does not verify against $PWD/ca.pem" >&2; exit 1; }
done
chmod 0644 ca.pem governance.xml governance.p7s permissions.xml permissions.p7s robot*/cert.pem
echo "[make_certificates] $out: CA, robots $*, governance.p7s (rtps protection $rtps_protection), permissions.p7s"
