"""The dashboard app: ``panel serve app.py`` (one fresh dashboard per browser session)."""
from dashboards import create_dashboard

create_dashboard().servable(title="Coach tripped rollover")
