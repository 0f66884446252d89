# PLACEHOLDER written on the deploy branch so that the package has its conffile: the runtime's
# default config (the lead's firmware/config/gliderd.yaml) replaces this file.
# Installed as /etc/gliderd/gliderd.yaml (a conffile); the unit runs
#   /usr/bin/gliderd --config /etc/gliderd/gliderd.yaml
# The vehicle files are installed in /usr/share/gliderd/vehicles/, the missions in
# /usr/share/gliderd/missions/, flight logs go to /var/log/gliderd, state to /var/lib/gliderd.
{}
