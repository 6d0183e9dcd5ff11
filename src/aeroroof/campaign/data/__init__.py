"""Bundled campaign files (package data).

One ``<name>.yaml`` per :class:`~aeroroof.campaign.spec.BuiltinCampaign`, loaded by
:func:`~aeroroof.campaign.spec.builtin_campaign`.
"""
